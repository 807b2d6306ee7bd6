// Issue 20: a scene the file places at survey coordinates loads, re-centred near its
// camera, to the floats of the same scene at the origin; what users read stays in the
// file's coordinates; and a scene too large for float32 even re-centred says so.
#include "scene/scene_origin.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gltf_test_builder.h"
#include "scene/camera_selection.h"
#include "scene/gltf_loader.h"
#include "scene/scene_summary.h"
#include "support/test_paths.h"
#include "support/translated_scene.h"

namespace pf {
namespace {

using test::scenePath;

// The placement: the Cornell box, camera included, moved by (t, t/2, -t).
glm::dvec3 surveyOffset(double t) { return {t, t / 2, -t}; }

// Largest distance between the file positions of `far` less `offset` and the positions
// of `near` (same triangles in the same order).
double largestDisplacement(const Scene& far, const Scene& near, const glm::dvec3& offset) {
    EXPECT_EQ(far.positions.size(), near.positions.size());
    double worst = 0;
    for (size_t i = 0; i < far.positions.size() && i < near.positions.size(); ++i)
        worst = std::max(worst, glm::length(far.inFile(far.positions[i]) - offset - glm::dvec3(near.positions[i])));
    return worst;
}

TEST(SceneOrigin, TranslatedCornellBoxLoadsToTheUntranslatedFloats) {
    const Scene base = loadScene(scenePath("cornell_box.gltf"));
    EXPECT_EQ(base.origin, glm::dvec3(0.0));  // near the file's origin: its own coordinates
    for (const char* t : {"1e3", "1e5", "1e7"}) {
        SCOPED_TRACE(t);
        const glm::dvec3 offset = surveyOffset(std::stod(t));
        const Scene far = loadScene(scenePath(std::string("cornell_box_at_") + t + ".gltf"));
        EXPECT_TRUE(far.warnings.empty()) << far.warnings.front();
        // Float noise of coordinates within ~64 units of the origin: a few 1e-6. In the
        // file's frame float32 would move them by 3e-5 at 1e3, 4e-3 at 1e5, 0.5 at 1e7.
        EXPECT_LT(largestDisplacement(far, base, offset), 1e-5);
        const glm::vec3 reach = glm::max(glm::abs(far.bounds.min), glm::abs(far.bounds.max));
        EXPECT_LT(std::max({reach.x, reach.y, reach.z}), 100.0f);
        ASSERT_EQ(far.cameras.size(), 1u);
        const glm::dvec3 eye = far.inFile(glm::vec3(far.cameras[0].worldFromCamera[3]));
        EXPECT_LT(glm::length(eye - offset - glm::dvec3(0.0, 1.0, 3.9)), 1e-5);
        for (int axis = 0; axis < 3; ++axis)
            EXPECT_EQ(far.cameras[0].worldFromCamera[axis], base.cameras[0].worldFromCamera[axis]);
    }
}

TEST(SceneOrigin, LightsAndAnimationFollowTheScene) {
    const glm::dvec3 offset = surveyOffset(1e6);
    const Scene plane = loadScene(scenePath("point_over_plane.gltf"));
    const Scene farPlane = test::loadTranslated("point_over_plane.gltf", offset);
    ASSERT_EQ(farPlane.lights.size(), 1u);
    EXPECT_LT(glm::length(farPlane.inFile(farPlane.lights[0].position) - offset - glm::dvec3(plane.lights[0].position)),
              1e-5);
    EXPECT_LT(largestDisplacement(farPlane, plane, offset), 1e-5);

    LoadOptions posed;
    posed.pose.time = 1.3;
    const Scene box = loadScene(scenePath("animated_box.gltf"), posed);
    const Scene farBox = test::loadTranslated("animated_box.gltf", offset, posed);
    EXPECT_LT(largestDisplacement(farBox, box, offset), 1e-5);
    const glm::dvec3 eye = farBox.inFile(glm::vec3(farBox.cameras.at(0).worldFromCamera[3]));
    EXPECT_LT(glm::length(eye - offset - glm::dvec3(box.inFile(glm::vec3(box.cameras.at(0).worldFromCamera[3])))),
              1e-5);
}

TEST(SceneOrigin, InfoReportsTheFilesCoordinates) {
    const Scene far = loadScene(scenePath("cornell_box_at_1e7.gltf"));
    const nlohmann::json info = describeScene(far);
    // Exact: the room spans x, z in [-1, 1] and y in [0, 2] around the offset.
    EXPECT_EQ(info["bounds"]["min"], nlohmann::json::array({1e7 - 1, 5e6, -1e7 - 1}));
    EXPECT_EQ(info["bounds"]["max"], nlohmann::json::array({1e7 + 1, 5e6 + 2, -1e7 + 1}));
    const auto eye = info["cameras"][0]["position"];
    EXPECT_NEAR(eye[0].get<double>(), 1e7, 1e-6);
    EXPECT_NEAR(eye[1].get<double>(), 5e6 + 1, 1e-6);
    EXPECT_NEAR(eye[2].get<double>(), -1e7 + 3.9, 1e-6);
    EXPECT_EQ(info["renderOrigin"], nlohmann::json::array({far.origin.x, far.origin.y, far.origin.z}));
    EXPECT_GT(far.origin.x, 1e7 - 100);
}

TEST(SceneOrigin, CentresNearTheCameraThatRenders) {
    // Two rooms 1e5 apart, the file's camera in the first: re-centred there...
    const Scene nearRoom = loadScene(scenePath("two_rooms_far.gltf"));
    EXPECT_LT(glm::length(nearRoom.origin), 100.0);
    // ... and at the second room for a camera transform placed in it (file coordinates).
    LoadOptions options;
    options.viewpoint.worldFromCamera = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1e5, 1, 0.5, 1};
    const Scene farRoom = loadScene(scenePath("two_rooms_far.gltf"), options);
    EXPECT_LT(glm::length(farRoom.origin - glm::dvec3(-1e5, 1, 0.5)), 100.0);
    // The same triangles either way, in the file's frame (the first room, 1e5 from the
    // second's origin, within its float steps of 0.008).
    EXPECT_LT(largestDisplacement(farRoom, nearRoom, nearRoom.origin), 1e-2);
}

TEST(SceneOrigin, CameraTransformsAreInTheFilesCoordinates) {
    const glm::dvec3 offset = surveyOffset(1e5);
    const Scene far = loadScene(scenePath("cornell_box_at_1e5.gltf"));
    // Camera 0's pose as the file has it: at (0, 1, 3.9) from the offset, unrotated.
    std::array<double, 16> pose = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, offset.x, offset.y + 1, offset.z + 3.9, 1};
    const Camera posed = selectCamera(far, 0, 1.0f, pose);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(posed.worldFromCamera[c][r], far.cameras[0].worldFromCamera[c][r], 1e-6) << c << r;
}

TEST(SceneOrigin, WarnsWhenTheExtentExceedsWhatFloatResolvesAtTheCamera) {
    const Scene two = loadScene(scenePath("two_rooms_far.gltf"));
    ASSERT_EQ(two.warnings.size(), 1u);
    EXPECT_NE(
        two.warnings[0].find("float32 resolves 0.00781 units there, more than 1/1024 of a typical triangle edge (1)"),
        std::string::npos)
        << two.warnings[0];
    EXPECT_TRUE(loadScene(scenePath("cornell_box_at_1e7.gltf")).warnings.empty());
    // The rule itself: far enough that a typical edge holds fewer than 1024 steps.
    Bounds b;
    b.extend({-1, -1, -1});
    b.extend({4000, 1, 1});
    EXPECT_TRUE(farGeometryWarning(b, 1.0).empty());      // step 2.4e-4 < 1/1024
    EXPECT_FALSE(farGeometryWarning(b, 0.125).empty());   // 2.4e-4 > 0.125/1024
}

TEST(SceneOrigin, TypicalEdgeIsTheMedianLongestEdgeRoundedDown) {
    GeometryMeasure m;
    EXPECT_EQ(m.typicalEdge(), 0.0);
    for (double e : {0.1, 3.0, 3.5, 5.0, 1000.0}) m.addTriangle({0, 0, 0}, {e, 0, 0}, {0, 0.5 * e, 0});
    EXPECT_EQ(m.typicalEdge(), 2.0);  // the median 3.5's power of two below
    EXPECT_EQ(m.bounds().max, glm::dvec3(1000.0, 500.0, 0.0));
}

TEST(SceneOrigin, SnapsSoThatTranslatingByGridStepsMovesTheOriginExactly) {
    GeometryMeasure m;
    m.addTriangle({-1, 0, -1}, {1, 0, -1}, {1, 2, -1});  // longest edge 2.83: typical 2, grid 128
    const std::optional<glm::dvec3> eye = glm::dvec3(0.3, 1.0, 3.9);
    EXPECT_EQ(chooseSceneOrigin(m, eye), glm::dvec3(0.0));  // clamped into the bounds, then snapped
    GeometryMeasure moved;
    const glm::dvec3 steps(128.0 * 1000, -128.0 * 77, 128.0 * 78125);
    moved.addTriangle(glm::dvec3(-1, 0, -1) + steps, glm::dvec3(1, 0, -1) + steps, glm::dvec3(1, 2, -1) + steps);
    EXPECT_EQ(chooseSceneOrigin(moved, *eye + steps), steps);
    EXPECT_EQ(chooseSceneOrigin(moved, std::nullopt), steps);  // no camera: the bounds' centre
}

}  // namespace
}  // namespace pf
