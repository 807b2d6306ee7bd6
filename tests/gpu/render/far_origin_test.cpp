// Issue 20: scenes the file places far from its origin render as they do at the origin
// (the loader re-centres them near the camera; ray offsets follow each triangle's own
// coordinates), and a scene whose parts lie far apart renders its near part right.
#include <gtest/gtest.h>

#include <cmath>

#include "render/renderer.h"
#include "render/settings_pose.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/render_image.h"
#include "support/test_paths.h"

namespace pf {
namespace {

RenderSettings small() {
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.passes = 3;
    s.photons = 8000;
    s.seed = 7;
    return s;
}

// bench/error_metrics.h's relMSE: mean((x - ref)^2 / (ref^2 + 0.01)).
double relMse(const Image& x, const Image& ref) {
    double sum = 0;
    for (size_t i = 0; i < x.rgb.size(); ++i) {
        const double d = double(x.rgb[i]) - ref.rgb[i];
        sum += d * d / (double(ref.rgb[i]) * ref.rgb[i] + 0.01);
    }
    return sum / double(x.rgb.size());
}

// Same seed, so the bound is float noise, far below the 0.057 two seeds differ by at
// 128x128 (issue 20) and the 0.11 the box had at 1e5 before it was re-centred.
TEST(FarOrigin, TranslatedCornellBoxRendersAsTheUntranslated) {
    const RenderSettings s = small();
    const Image base = test::renderImage(loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s)), s);
    ASSERT_GT(test::meanOf(base), 0.0);
    for (const char* t : {"1e3", "1e5", "1e7"}) {
        SCOPED_TRACE(t);
        const Scene far = loadScene(test::scenePath(std::string("cornell_box_at_") + t + ".gltf"), loadOptionsFor(s));
        const Image img = test::renderImage(far, s);
        EXPECT_LT(relMse(img, base), 1e-3);
        EXPECT_NEAR(test::meanOf(img) / test::meanOf(base), 1.0, 0.005);
    }
}

// The file's camera pose passed back as a camera transform (file coordinates, as a
// batch sends them) renders the camera's own image at survey coordinates.
TEST(FarOrigin, CameraTransformInTheFilesCoordinatesRendersTheCamerasView) {
    RenderSettings s = small();
    const std::string file = test::scenePath("cornell_box_at_1e5.gltf");
    const Image own = test::renderImage(loadScene(file, loadOptionsFor(s)), s);
    s.cameraTransform = std::array<double, 16>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1e5, 5e4 + 1, -1e5 + 3.9, 1};
    const Image posed = test::renderImage(loadScene(file, loadOptionsFor(s)), s);
    EXPECT_LT(relMse(posed, own), 1e-3);
    // A pose one step to the left is another image (the test can fail).
    s.cameraTransform->at(12) -= 0.4;
    EXPECT_GT(relMse(test::renderImage(loadScene(file, loadOptionsFor(s)), s), own), 1e-2);
}

// Two rooms 1e5 apart, the camera in one: the near room renders as the room alone (the
// same radius, so that the far room's area does not widen the automatic one), with the
// warning that the far room is beyond what float32 resolves.
TEST(FarOrigin, NearRoomOfTwoFarApartRoomsRendersAsTheRoomAlone) {
    RenderSettings s = small();
    s.radius = 0.05;
    const Image alone = test::renderImage(loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s)), s);
    const Scene two = loadScene(test::scenePath("two_rooms_far.gltf"), loadOptionsFor(s));
    ASSERT_EQ(two.warnings.size(), 1u);
    EXPECT_NE(two.warnings[0].find("float32 resolves"), std::string::npos);
    const Image img = test::renderImage(two, s);
    EXPECT_LT(relMse(img, alone), 1e-3);
    EXPECT_NEAR(test::meanOf(img) / test::meanOf(alone), 1.0, 0.005);
}

}  // namespace
}  // namespace pf
