#include "scene/camera_selection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gltf_test_builder.h"
#include "support/test_paths.h"

namespace pf {
namespace {

TEST(CameraSelection, FramesTheBoundingSphereFromPlusZWhenTheFileHasNoCamera) {
    Scene scene;
    scene.bounds.extend({-1, -1, -1});
    scene.bounds.extend({1, 3, 1});
    const Camera camera = selectCamera(scene, -1, 2.0f);
    EXPECT_TRUE(camera.isDefault);
    EXPECT_EQ(camera.yfov, kDefaultYfov);
    const glm::vec3 eye(camera.worldFromCamera[3]);
    const float radius = 0.5f * glm::length(glm::vec3(2, 4, 2));
    // Wider than tall: the vertical half-angle limits the fit.
    EXPECT_NEAR(eye.x, 0.0f, 1e-6);
    EXPECT_NEAR(eye.y, 1.0f, 1e-6);
    EXPECT_NEAR(eye.z, radius / std::sin(0.5f * kDefaultYfov), 1e-5);
    EXPECT_EQ(glm::vec3(camera.worldFromCamera[2]), glm::vec3(0, 0, 1));  // looks down -z
    // Taller than wide: the horizontal half-angle limits it, so the camera backs off.
    const Camera tall = selectCamera(scene, -1, 0.5f);
    EXPECT_GT(tall.worldFromCamera[3].z, camera.worldFromCamera[3].z);
}

TEST(CameraSelection, PrefersTheFilesCameras) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    EXPECT_FALSE(selectCamera(scene, -1, 1.0f).isDefault);
    EXPECT_EQ(selectCamera(scene, 0, 1.0f).name, "front");
    EXPECT_SCENE_ERROR(selectCamera(scene, 1, 1.0f), "the scene has 1 camera");
    Scene none = scene;
    none.cameras.clear();
    EXPECT_TRUE(selectCamera(none, -1, 1.0f).isDefault);
    EXPECT_SCENE_ERROR(selectCamera(none, 0, 1.0f), "the scene has 0 cameras");
}

}  // namespace
}  // namespace pf
