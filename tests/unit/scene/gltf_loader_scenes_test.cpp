// The committed scenes (scenes/generate.py) load with the counts, materials, lights and
// cameras they were made with, and without a single warning.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numbers>

#include "common/error.h"
#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"
#include "scene/gltf_textures.h"
#include "support/test_paths.h"

namespace pf {
namespace {

using test::scenePath;

const Material& materialNamed(const Scene& scene, const std::string& name) {
    for (const Material& m : scene.materials) {
        if (m.name == name) return m;
    }
    throw std::runtime_error("no material " + name);
}

size_t trianglesWith(const Scene& scene, const std::string& material) {
    size_t n = 0;
    for (uint32_t m : scene.materialIndex) n += scene.materials[m].name == material;
    return n;
}

TEST(GltfLoader, EveryCommittedSceneLoadsWithoutWarnings) {
    for (const char* name :
         {"cornell_box.gltf", "cornell_box.glb", "glass_mirror_box.gltf",
          "caustic_ring.gltf", "furnace.gltf", "point_over_plane.gltf",
          "textured_plane.gltf", "thin_glass.gltf", "nearest_checker.gltf",
          "rough_materials.gltf", "mapped_materials.gltf", "sun_room.gltf", "sun_room_portal.gltf",
          "cornell_box_at_1e3.gltf", "cornell_box_at_1e5.gltf", "cornell_box_at_1e7.gltf"}) {
        SCOPED_TRACE(name);
        Scene scene = loadScene(scenePath(name));
        EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();
        EXPECT_EQ(scene.cameras.size(), 1u);
        EXPECT_EQ(scene.contentHash.size(), 64u);
        EXPECT_EQ(scene.positions.size(), 3 * scene.triangleCount());
        EXPECT_EQ(scene.normals.size(), scene.positions.size());
        EXPECT_EQ(scene.uvs.size(), scene.positions.size());
        EXPECT_EQ(scene.hasVertexNormals.size(), scene.triangleCount());
        EXPECT_EQ(scene.materials.back().name, "default grey Lambertian");
    }
}

TEST(GltfLoader, AnimatedBoxLoadsPosedWithoutWarnings) {
    LoadOptions options;
    options.pose.time = 1.0;
    const Scene scene = loadScene(scenePath("animated_box.gltf"), options);
    EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();
    ASSERT_EQ(scene.animations.size(), 1u);
    EXPECT_EQ(scene.animations[0].name, "frames");
    EXPECT_DOUBLE_EQ(scene.animations[0].end, 2.0);
    EXPECT_EQ(scene.animations[0].channels, 3u);
    EXPECT_EQ(scene.triangleCount(), 12u + 12u);  // the room and the box
    const Scene rest = loadScene(scenePath("animated_box.gltf"));
    ASSERT_EQ(rest.warnings.size(), 1u);
    EXPECT_NE(rest.warnings[0].find("not applied: no time given"), std::string::npos);
}

TEST(GltfLoader, NearestCheckerIsNearestFiltered) {
    const Scene scene = loadScene(scenePath("nearest_checker.gltf"));
    ASSERT_EQ(scene.textures.size(), 1u);
    EXPECT_TRUE(scene.textures[0].nearest);
    EXPECT_EQ(scene.textures[0].wrapS, Texture::Wrap::kClamp);
}

TEST(GltfLoader, LoadsCornellBoxTriangleCountAndMaterials) {
    Scene scene = loadScene(scenePath("cornell_box.gltf"));
    EXPECT_EQ(scene.triangleCount(), 36u);  // 5 walls, the light, two boxes of 12
    EXPECT_EQ(scene.materials.size(), 5u);  // white, red, green, light + default
    EXPECT_EQ(trianglesWith(scene, "white"), 6u + 24u);
    EXPECT_EQ(trianglesWith(scene, "red"), 2u);
    EXPECT_EQ(trianglesWith(scene, "green"), 2u);
    EXPECT_EQ(scene.emissiveTriangleCount(), 2u);
    EXPECT_NEAR(materialNamed(scene, "red").baseColor.x, 0.63f, 1e-6);
    EXPECT_EQ(materialNamed(scene, "light").emission, glm::vec3(15.0f));
    EXPECT_FALSE(scene.hasGlass());
    EXPECT_FALSE(scene.hasMirror());
    EXPECT_TRUE(scene.lights.empty());
    EXPECT_NEAR(scene.cameras[0].yfov, 0.6911f, 1e-6);
    EXPECT_EQ(glm::vec3(scene.cameras[0].worldFromCamera[3]),
              glm::vec3(0.0f, 1.0f, 3.9f));
    EXPECT_EQ(scene.bounds.min, glm::vec3(-1.0f, 0.0f, -1.0f));
    EXPECT_EQ(scene.bounds.max, glm::vec3(1.0f, 2.0f, 1.0f));
    // The light faces down, just below the ceiling.
    for (size_t t = 0; t < scene.triangleCount(); ++t) {
        if (!scene.materials[scene.materialIndex[t]].isEmissive()) continue;
        EXPECT_NEAR(scene.positions[3 * t].y, 1.98f, 1e-6);
        EXPECT_NEAR(scene.normals[3 * t].y, -1.0f, 1e-6);
    }
}

TEST(GltfLoader, CornellGlbAndGltfGiveIdenticalTriangles) {
    Scene text = loadScene(scenePath("cornell_box.gltf"));
    Scene binary = loadScene(scenePath("cornell_box.glb"));
    EXPECT_EQ(text.positions, binary.positions);
    EXPECT_EQ(text.normals, binary.normals);
    EXPECT_EQ(text.materialIndex, binary.materialIndex);
    EXPECT_NE(text.contentHash, binary.contentHash);
}

TEST(GltfLoader, DecidesGlbByMagicNotExtension) {
    auto dir = test::scratchDir("magic");
    std::filesystem::copy_file(scenePath("cornell_box.glb"),
                               dir / "actually_binary.gltf");
    EXPECT_EQ(loadScene(dir / "actually_binary.gltf").triangleCount(), 36u);
}

TEST(GltfLoader, LoadsMappedMaterialsWithRoughGlassNormalMapAndAlphaMask) {
    Scene scene = loadScene(scenePath("mapped_materials.gltf"));
    EXPECT_EQ(scene.triangleCount(), 12u + 960u + 2u + 2u);
    const Material& glass = materialNamed(scene, "rough_glass");
    EXPECT_EQ(glass.roughness, 0.2f);
    EXPECT_FALSE(glass.thinWalled);
    EXPECT_TRUE(glass.hasMicrofacet());
    const Material& tile = materialNamed(scene, "rippled_tile");
    ASSERT_GE(tile.normalTexture, 0);
    EXPECT_EQ(tile.normalScale, 1.0f);
    const Material& card = materialNamed(scene, "checker_card");
    EXPECT_EQ(card.alphaMode, Material::AlphaMode::kMask);
    EXPECT_EQ(card.alphaCutoff, 0.5f);
    ASSERT_GE(card.baseColorTexture, 0);
    const Texture& checker = scene.textures[size_t(card.baseColorTexture)];
    EXPECT_EQ(checker.rgba[3], 1.0f);                       // texel (0, 0): opaque
    EXPECT_EQ(checker.rgba[4 * (32 / 4) + 3], 0.0f);        // the next cell: cut out
    // The tile's tangents, generated (no TANGENT): +u runs along +x on the floor.
    ASSERT_EQ(scene.tangents.size(), scene.normals.size());
    for (size_t t = 0; t < scene.triangleCount(); ++t) {
        if (scene.materials[scene.materialIndex[t]].name != "rippled_tile") continue;
        EXPECT_NEAR(scene.tangents[3 * t].x, 1.0f, 1e-6f);
        EXPECT_EQ(scene.tangents[3 * t].w, 1.0f);
    }
}

TEST(GltfLoader, LoadsGlassMirrorBoxAsSolidGlassAndMirror) {
    Scene scene = loadScene(scenePath("glass_mirror_box.gltf"));
    EXPECT_EQ(scene.triangleCount(), 12u + 2u * 960u);
    const Material& glass = materialNamed(scene, "glass");
    EXPECT_EQ(glass.transmission, 1.0f);
    EXPECT_EQ(glass.ior, 1.5f);
    EXPECT_FALSE(glass.thinWalled);
    EXPECT_EQ(materialNamed(scene, "mirror").metallic, 1.0f);
    EXPECT_TRUE(scene.hasGlass());
    EXPECT_TRUE(scene.hasMirror());
    EXPECT_EQ(trianglesWith(scene, "glass"), 960u);
    for (size_t t = 0; t < scene.triangleCount(); ++t)
        EXPECT_EQ(scene.hasVertexNormals[t], 1);
}

TEST(GltfLoader, LoadsCausticRingWithPointLightInWattsPerSteradian) {
    Scene scene = loadScene(scenePath("caustic_ring.gltf"));
    EXPECT_EQ(scene.triangleCount(), 2u + 8u * 128u + 960u);  // plane, ring, sphere
    ASSERT_EQ(scene.lights.size(), 1u);
    const PunctualLight& light = scene.lights[0];
    EXPECT_EQ(light.type, PunctualLight::Type::kPoint);
    EXPECT_NEAR(light.intensity.x, 13660.0f / 683.0f, 1e-4);
    EXPECT_NEAR(glm::distance(scene.inFile(light.position), glm::dvec3(0.0, 1.2, 3.0)), 0.0, 1e-6);
    EXPECT_EQ(scene.emissiveTriangleCount(), 0u);
    EXPECT_TRUE(scene.hasMirror());
    EXPECT_TRUE(scene.hasGlass());
    // The camera looks at the origin from (0, 2.6, 2.6).
    const glm::vec3 view = -glm::vec3(scene.cameras[0].worldFromCamera[2]);
    EXPECT_NEAR(glm::dot(view, glm::normalize(glm::vec3(0.0f, -1.0f, -1.0f))), 1.0f,
                1e-5);
}

TEST(GltfLoader, LoadsFurnaceWithInwardNormalsAndAnalyticExtras) {
    Scene scene = loadScene(scenePath("furnace.gltf"));
    const auto extras = nlohmann::json::parse(scene.extrasJson);
    const double a = extras.at("albedo"), e = extras.at("emission");
    EXPECT_EQ(a, 0.5);
    EXPECT_EQ(e, 1.0);
    EXPECT_EQ(extras.at("expectedRadiance").get<double>(), e / (1 - a));
    ASSERT_EQ(scene.materials.size(), 2u);
    EXPECT_EQ(scene.materials[0].emission, glm::vec3(float(e)));  // 0.5 x strength 2
    EXPECT_EQ(scene.materials[0].baseColor, glm::vec3(float(a)));
    EXPECT_TRUE(scene.materials[0].doubleSided);
    EXPECT_EQ(scene.emissiveTriangleCount(), scene.triangleCount());
    for (size_t i = 0; i < scene.positions.size(); ++i)
        ASSERT_LT(glm::dot(scene.normals[i], scene.positions[i]), 0.0f) << i;
    for (size_t t = 0; t < scene.triangleCount(); ++t) {
        const glm::vec3* p = &scene.positions[3 * t];
        ASSERT_LT(glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), p[0] + p[1] + p[2]),
                  0.0f);
    }
    EXPECT_EQ(glm::vec3(scene.cameras[0].worldFromCamera[3]), glm::vec3(0.0f));
}

TEST(GltfLoader, LoadsPointOverPlaneWhoseAnalyticRadianceIsOne) {
    Scene scene = loadScene(scenePath("point_over_plane.gltf"));
    const auto extras = nlohmann::json::parse(scene.extrasJson);
    const double candela = extras.at("intensityCandela"), d = extras.at("height"),
                 rho = extras.at("albedo");
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_NEAR(scene.lights[0].intensity.y, candela / 683.0, 1e-4);
    EXPECT_NEAR(scene.lights[0].position.y, d, 1e-6);
    EXPECT_NEAR(rho * scene.lights[0].intensity.y / (std::numbers::pi * d * d), 1.0,
                1e-5);
    EXPECT_NEAR(extras.at("expectedRadiance").get<double>(), 1.0, 1e-6);
    EXPECT_EQ(scene.materials[0].baseColor, glm::vec3(float(rho)));
    // The camera, above the light, looks straight down.
    const glm::mat4& camera = scene.cameras[0].worldFromCamera;
    EXPECT_NEAR(-camera[2].y, -1.0f, 1e-6);  // the view direction is -z
    EXPECT_GT(camera[3].y, scene.lights[0].position.y);
}

TEST(GltfLoader, LoadsTexturedPlaneAndDecodesSrgbTexels) {
    Scene scene = loadScene(scenePath("textured_plane.gltf"));
    ASSERT_EQ(scene.textures.size(), 1u);
    const Texture& t = scene.textures[0];
    EXPECT_EQ(t.width, 64);
    EXPECT_EQ(t.height, 64);
    EXPECT_EQ(t.wrapS, Texture::Wrap::kRepeat);
    // Texel (0, 0) is sRGB (128, 64, 32); texel (8, 0) is (230, 230, 230).
    EXPECT_NEAR(t.rgba[0], 0.2158605f, 1e-6);
    EXPECT_NEAR(t.rgba[1], 0.0512695f, 1e-6);
    EXPECT_NEAR(t.rgba[2], 0.0144438f, 1e-6);
    EXPECT_EQ(t.rgba[3], 1.0f);
    EXPECT_NEAR(t.rgba[4 * 8], gltf::srgbToLinear(230.0f / 255.0f), 1e-7);
    const Material& m = materialNamed(scene, "checker");
    EXPECT_EQ(m.baseColorTexture, 0);
    float maxU = 0;
    for (size_t t2 = 0; t2 < scene.triangleCount(); ++t2) {
        if (scene.materialIndex[t2] != 0) continue;
        for (int k = 0; k < 3; ++k) maxU = std::max(maxU, scene.uvs[3 * t2 + k].x);
    }
    EXPECT_EQ(maxU, 2.0f);  // tiled twice, repeating
}

TEST(GltfLoader, LoadsThinGlassAsThinWalled) {
    Scene scene = loadScene(scenePath("thin_glass.gltf"));
    const Material& pane = materialNamed(scene, "thin_glass");
    EXPECT_TRUE(pane.thinWalled);
    EXPECT_EQ(pane.transmission, 1.0f);
    EXPECT_TRUE(pane.doubleSided);
    EXPECT_TRUE(scene.hasGlass());
    EXPECT_EQ(scene.triangleCount(), 8u);
}

TEST(GltfLoader, LoadsEveryFuzzerSeedWithoutAFolder) {
    for (const auto& entry :
         std::filesystem::directory_iterator(test::sourceDir() / "tests/fuzz/corpus")) {
        SCOPED_TRACE(entry.path().string());
        std::ifstream in(entry.path(), std::ios::binary);
        const std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
        Scene scene = test::loadBytes(bytes);
        EXPECT_GT(scene.triangleCount(), 0u);
        if (entry.path().filename() != "feature_mix.glb") continue;
        // An image in a bufferView, strip + fan, spot + directional, a mirroring node.
        EXPECT_EQ(scene.triangleCount(), 2u + 12u + 2u + 2u);
        ASSERT_EQ(scene.textures.size(), 1u);
        EXPECT_EQ(scene.textures[0].width, 4);
        ASSERT_EQ(scene.lights.size(), 2u);
        EXPECT_EQ(scene.lights[0].type, PunctualLight::Type::kSpot);
        EXPECT_NEAR(scene.lights[0].direction.y, -1.0f, 1e-5);
        EXPECT_EQ(scene.lights[1].type, PunctualLight::Type::kDirectional);
        EXPECT_EQ(scene.warnings,
                  std::vector<std::string>{
                      "light 'spot': range 10 ignored (inverse-square falloff)"});
    }
}

TEST(GltfLoader, MissingSceneFileIsSceneError) {
    try {
        loadScene(scenePath("no_such_scene.gltf"));
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("GltfLoader::loadScene(): "),
                  std::string::npos);
        EXPECT_NE(std::string(e.what()).find("not a readable file"), std::string::npos);
    }
}

}  // namespace
}  // namespace pf
