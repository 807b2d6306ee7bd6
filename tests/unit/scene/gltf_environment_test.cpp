// PHOTONFARM_lights_environment in the loader (scene/gltf_environment.h): the root
// extension becomes Scene::environment (colour, strength, rotation, the image's file
// resolved beside the glTF, not read), and malformed input is refused saying what is
// wrong.
#include <gtest/gtest.h>

#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"
#include "scene/scene_summary.h"
#include "support/test_paths.h"

namespace pf {
namespace {

namespace fs = std::filesystem;
using test::GltfBuilder;

GltfBuilder withEnvironment(nlohmann::json extension) {
    GltfBuilder b;
    b.addTriangles(test::unitTriangle());
    b.doc()["extensionsUsed"] = {"PHOTONFARM_lights_environment"};
    b.doc()["extensions"]["PHOTONFARM_lights_environment"] = extension;
    return b;
}

}  // namespace

TEST(GltfEnvironment, ConstantColourStrengthAndRotation) {
    const Scene scene =
        test::loadText(withEnvironment({{"color", {0.5, 0.25, 1.0}}, {"strength", 2.0}, {"rotation", 0.5}})
                           .gltfEmbedded());
    ASSERT_TRUE(scene.environment.has_value());
    EXPECT_EQ(scene.environment->radiance(), glm::vec3(1.0f, 0.5f, 2.0f));
    EXPECT_FLOAT_EQ(scene.environment->rotation, 0.5f);
    EXPECT_FALSE(scene.environment->hasImage());
    // It is a light: no "no lights" warning, no unsupported-extension warning.
    EXPECT_FALSE(test::hasWarning(scene, "no lights"));
    EXPECT_FALSE(test::hasWarning(scene, "PHOTONFARM_lights_environment"));
    EXPECT_EQ(describeScene(scene)["lights"]["environment"]["strength"], 2.0);
    // Defaults: white, strength 1, no rotation.
    const Scene plain = test::loadText(withEnvironment(nlohmann::json::object()).gltfEmbedded());
    ASSERT_TRUE(plain.environment.has_value());
    EXPECT_EQ(plain.environment->radiance(), glm::vec3(1.0f));
    // Without the extension: none.
    GltfBuilder none;
    none.addTriangles(test::unitTriangle());
    EXPECT_FALSE(test::loadText(none.gltfEmbedded()).environment.has_value());
}

// The image is named beside the glTF and resolved there; its pixels are read by the
// engine's side (image/environment_image.h), not by the loader.
TEST(GltfEnvironment, ImageUriIsResolvedBesideTheGltf) {
    const fs::path dir = test::scratchDir("environment");
    GltfBuilder b = withEnvironment({{"uri", "sky%20light.hdr"}});
    const fs::path file = b.writeGltf(dir, "scene");
    const Scene scene = loadScene(file);
    ASSERT_TRUE(scene.environment.has_value());
    EXPECT_EQ(fs::path(scene.environment->image).filename(), "sky light.hdr");
    EXPECT_EQ(fs::weakly_canonical(fs::path(scene.environment->image).parent_path()), fs::weakly_canonical(dir));
    EXPECT_TRUE(scene.environment->rgb.empty());
}

TEST(GltfEnvironment, MalformedExtensionsAreRefused) {
    auto load = [](nlohmann::json extension) { return test::loadText(withEnvironment(extension).gltfEmbedded()); };
    EXPECT_SCENE_ERROR(load({{"color", {1, 1}}}), "'color' must be an array of three numbers");
    EXPECT_SCENE_ERROR(load({{"color", {1, -1, 1}}}), "'color' must be three finite non-negative numbers");
    EXPECT_SCENE_ERROR(load({{"strength", -2}}), "'strength' must be a finite non-negative number");
    EXPECT_SCENE_ERROR(load({{"strength", "bright"}}), "'strength' must be a finite non-negative number");
    EXPECT_SCENE_ERROR(load({{"rotation", "90deg"}}), "'rotation' must be a finite number");
    EXPECT_SCENE_ERROR(load({{"colour", {1, 1, 1}}}), "unknown member 'colour'");
    EXPECT_SCENE_ERROR(load({{"uri", 3}}), "'uri' must be a non-empty string");
    EXPECT_SCENE_ERROR(load({{"uri", "data:image/vnd.radiance;base64,AAAA"}}), "'uri' is a data: URI");
    // A scene from memory has no folder to find the file in.
    EXPECT_SCENE_ERROR(load({{"uri", "sky.hdr"}}), "which a scene loaded from memory");
    const fs::path dir = test::scratchDir("environment");
    EXPECT_SCENE_ERROR(loadScene(withEnvironment({{"uri", "../sky.hdr"}}).writeGltf(dir, "scene")),
                       "'..' is not allowed");
    // Well formed but dark: a warning.
    EXPECT_TRUE(test::hasWarning(load({{"strength", 0}}), "lights nothing"));
}

}  // namespace pf
