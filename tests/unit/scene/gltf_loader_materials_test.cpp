// Materials, lights and cameras: what is modelled, in which units, and the warnings
// for what is not.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "gltf_test_builder.h"

namespace pf {
namespace {

using nlohmann::json;
using test::GltfBuilder;
using test::hasWarning;
using test::loadText;
using test::unitTriangle;

// A lit triangle with material `material` (JSON), returning the loaded scene.
Scene withMaterial(const json& material) {
    GltfBuilder b;
    b.addTriangles(unitTriangle(), b.addMaterial(material));
    b.addTriangles({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}});  // the emissive one keeps it lit
    return loadText(b.gltfEmbedded());
}

json pbr(double metallic, double roughness, json base = {0.5, 0.5, 0.5, 1.0}) {
    return {{"baseColorFactor", base},
            {"metallicFactor", metallic},
            {"roughnessFactor", roughness}};
}

TEST(GltfLoader, MultipliesEmissionByEmissiveStrength) {
    Scene scene = withMaterial(
        {{"name", "lamp"},
         {"pbrMetallicRoughness", pbr(0, 1)},
         {"emissiveFactor", {1.0, 0.5, 0.25}},
         {"extensions",
          {{"KHR_materials_emissive_strength", {{"emissiveStrength", 8.0}}}}}});
    EXPECT_EQ(scene.materials[1].emission, glm::vec3(8.0f, 4.0f, 2.0f));
    EXPECT_TRUE(scene.warnings.empty());
}

TEST(GltfLoader, ReadsTheMetallicRoughnessModel) {
    // metallic is a continuous weight now; roughness is kept for GGX.
    Scene brushed =
        withMaterial({{"name", "brushed"}, {"pbrMetallicRoughness", pbr(0.9, 0.6)}});
    const Material& metal = brushed.materials[1];
    EXPECT_EQ(metal.metallic, 0.9f);
    EXPECT_EQ(metal.roughness, 0.6f);
    EXPECT_EQ(metal.baseColor, glm::vec3(0.5f));  // the conductor's F0
    EXPECT_TRUE(metal.rough());
    EXPECT_TRUE(metal.hasMicrofacet());
    EXPECT_TRUE(brushed.warnings.empty()) << brushed.warnings.front();
    // A smooth metal is a perfect mirror, said aloud when it was not quite smooth.
    Scene chrome =
        withMaterial({{"name", "chrome"}, {"pbrMetallicRoughness", pbr(1, 0.05)}});
    EXPECT_FALSE(chrome.materials[1].rough());
    EXPECT_TRUE(hasWarning(chrome, "material 'chrome': roughness 0.05 below 0.1: its "
                                   "specular lobe is rendered as a perfect mirror"));
    Scene mirror = withMaterial({{"pbrMetallicRoughness", pbr(1, 0)}});
    EXPECT_FALSE(mirror.materials[1].hasMicrofacet());
    EXPECT_TRUE(mirror.warnings.empty());
}

TEST(GltfLoader, GivesDielectricsTheirSpecularLayer) {
    // glTF's default dielectric: a GGX layer with F0 0.04 (ior 1.5) over Lambertian.
    Scene plastic =
        withMaterial({{"name", "plastic"}, {"pbrMetallicRoughness", pbr(0, 0.3)}});
    EXPECT_EQ(plastic.materials[1].specular, 1.0f);
    EXPECT_EQ(plastic.materials[1].ior, 1.5f);
    EXPECT_TRUE(plastic.materials[1].hasMicrofacet());
    EXPECT_TRUE(plastic.warnings.empty());
    Scene coated = withMaterial(
        {{"pbrMetallicRoughness", pbr(0, 0.5)},
         {"extensions",
          {{"KHR_materials_ior", {{"ior", 2.0}}},
           {"KHR_materials_specular",
            {{"specularFactor", 0.5}, {"specularColorFactor", {1.0, 0.5, 0.25}}}}}}});
    EXPECT_EQ(coated.materials[1].ior, 2.0f);
    EXPECT_EQ(coated.materials[1].specular, 0.5f);
    EXPECT_EQ(coated.materials[1].specularColor, glm::vec3(1.0f, 0.5f, 0.25f));
    // specularFactor 0 (what Blender writes for a purely diffuse surface): Lambertian.
    Scene blender = withMaterial(
        {{"pbrMetallicRoughness", pbr(0, 0.1)},
         {"extensions", {{"KHR_materials_specular", {{"specularFactor", 0.0}}}}}});
    EXPECT_FALSE(blender.materials[1].hasMicrofacet());
    EXPECT_TRUE(blender.warnings.empty());
    // A smooth layer reflects as a mirror, with a warning below the threshold.
    Scene varnish =
        withMaterial({{"name", "varnish"}, {"pbrMetallicRoughness", pbr(0, 0.05)}});
    EXPECT_TRUE(hasWarning(varnish, "material 'varnish': roughness 0.05 below 0.1"));
}

TEST(GltfLoader, DistinguishesSolidAndThinWalledGlass) {
    const json transmission = {{"transmissionFactor", 1.0}};
    Scene thin =
        withMaterial({{"pbrMetallicRoughness", pbr(0, 0)},
                      {"extensions", {{"KHR_materials_transmission", transmission}}}});
    EXPECT_TRUE(thin.materials[1].thinWalled);
    EXPECT_EQ(thin.materials[1].ior, 1.5f);
    EXPECT_TRUE(thin.warnings.empty());
    Scene solid =
        withMaterial({{"name", "water"},
                      {"pbrMetallicRoughness", pbr(0, 0)},
                      {"extensions",
                       {{"KHR_materials_transmission", transmission},
                        {"KHR_materials_ior", {{"ior", 1.33}}},
                        {"KHR_materials_volume",
                         {{"thicknessFactor", 0.5},
                          {"attenuationDistance", 2.0},
                          {"attenuationColor", {0.5, 0.25, 1.0}}}}}}});
    EXPECT_FALSE(solid.materials[1].thinWalled);
    EXPECT_EQ(solid.materials[1].transmission, 1.0f);
    EXPECT_NEAR(solid.materials[1].ior, 1.33f, 1e-6);
    // Beer-Lambert: what is left after attenuationDistance is attenuationColor.
    const glm::vec3 sigma = solid.materials[1].attenuation;
    EXPECT_NEAR(std::exp(-sigma.x * 2.0), 0.5, 1e-6);
    EXPECT_NEAR(std::exp(-sigma.y * 2.0), 0.25, 1e-6);
    EXPECT_EQ(sigma.z, 0.0f);
    EXPECT_TRUE(solid.warnings.empty()) << solid.warnings.front();
}

TEST(GltfLoader, GivesPrimitivesWithoutMaterialAGreyLambertian) {
    GltfBuilder b;
    b.addTriangles(unitTriangle(), -1);
    b.addTriangles({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
    Scene scene = loadText(b.gltfEmbedded());
    const Material& used = scene.materials[scene.materialIndex[0]];
    EXPECT_EQ(used.baseColor, glm::vec3(0.8f));
    EXPECT_EQ(used.metallic, 0.0f);
    EXPECT_TRUE(hasWarning(scene, "primitive without material: default grey Lambertian"));
}

TEST(GltfLoader, WarnsAboutAlphaTextureTransformAndIgnoredTextures) {
    GltfBuilder b;
    const auto png = test::pngRgb(2, 1, {{10, 20, 30}, {40, 50, 60}});
    b.doc()["images"] = {{{"uri", "data:image/png;base64," + test::base64(png)}}};
    b.doc()["textures"] = {{{"source", 0}}};
    const int m = b.addMaterial(
        {{"name", "decal"},
         {"alphaMode", "BLEND"},
         {"normalTexture", {{"index", 0}}},
         {"emissiveTexture", {{"index", 0}}},
         {"pbrMetallicRoughness",
          {{"metallicFactor", 0},
           {"baseColorTexture",
            {{"index", 0},
             {"extensions", {{"KHR_texture_transform", {{"scale", {2, 2}}}}}}}}}}});
    b.doc()["extensionsUsed"] = {"KHR_texture_transform", "KHR_materials_clearcoat"};
    b.doc()["extensionsRequired"] = {"KHR_mesh_quantization"};
    b.addTriangles(unitTriangle(), m);
    Scene scene = loadText(b.gltfEmbedded());
    EXPECT_FALSE(hasWarning(scene, "alphaMode"));
    EXPECT_EQ(scene.materials[size_t(m)].alphaMode, Material::AlphaMode::kBlend);
    // KHR_texture_transform is applied: scale 2 doubles the uv.
    ASSERT_GE(scene.materials[size_t(m)].baseColorTexture, 0);
    const glm::mat3& uv = scene.textures[size_t(scene.materials[size_t(m)].baseColorTexture)].uvTransform;
    EXPECT_EQ(uv * glm::vec3(0.25f, 0.5f, 1.0f), glm::vec3(0.5f, 1.0f, 1.0f));
    EXPECT_FALSE(hasWarning(scene, "normalTexture ignored"));
    EXPECT_GE(scene.materials[size_t(m)].normalTexture, 0);
    EXPECT_FALSE(hasWarning(scene, "emissiveTexture"));  // emissiveFactor 0: nothing to texture
    EXPECT_EQ(scene.materials[size_t(m)].emissiveTexture, -1);
    EXPECT_FALSE(hasWarning(scene, "extension KHR_texture_transform is not supported"));
    EXPECT_TRUE(hasWarning(scene, "extension KHR_materials_clearcoat is not supported"));
    EXPECT_TRUE(
        hasWarning(scene, "required extension KHR_mesh_quantization is not supported"));
    EXPECT_TRUE(hasWarning(scene, "lack the TEXCOORD set"));
    EXPECT_TRUE(hasWarning(scene, "scene has no lights: the image will be black"));
}

TEST(GltfLoader, ReadsEmissiveTexturesAsSrgb) {
    GltfBuilder b;
    const auto png = test::pngRgb(1, 1, {{128, 64, 32}});
    b.doc()["images"] = {{{"uri", "data:image/png;base64," + test::base64(png)}}};
    b.doc()["textures"] = {{{"source", 0}}};
    const int m = b.addMaterial({{"name", "screen"},
                                 {"emissiveFactor", {1.0, 1.0, 1.0}},
                                 {"emissiveTexture", {{"index", 0}}},
                                 {"pbrMetallicRoughness", pbr(0, 1)}});
    b.addTriangles(unitTriangle(), m);
    Scene scene = loadText(b.gltfEmbedded());
    const Material& screen = scene.materials[size_t(m)];
    ASSERT_GE(screen.emissiveTexture, 0);
    EXPECT_NEAR(scene.textures[size_t(screen.emissiveTexture)].rgba[0], 0.2158605f, 1e-6f);
    EXPECT_FALSE(hasWarning(scene, "emissiveTexture"));
}

// The textures inside KHR_materials_transmission and KHR_materials_specular: the
// transmission and specular ones linear, specularColor sRGB, each with its transform.
TEST(GltfLoader, ReadsTransmissionAndSpecularTextures) {
    GltfBuilder b;
    const auto png = test::pngRgb(1, 1, {{128, 64, 32}});
    b.doc()["images"] = {{{"uri", "data:image/png;base64," + test::base64(png)}}};
    b.doc()["textures"] = {{{"source", 0}}};
    const int m = b.addMaterial(
        {{"name", "frosted"},
         {"pbrMetallicRoughness", pbr(0, 0.5)},
         {"extensions",
          {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}, {"transmissionTexture", {{"index", 0}}}}},
           {"KHR_materials_specular",
            {{"specularTexture", {{"index", 0}}},
             {"specularColorTexture",
              {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"scale", {2, 2}}}}}}}}}}}}});
    b.doc()["extensionsUsed"] = {"KHR_materials_transmission", "KHR_materials_specular", "KHR_texture_transform"};
    b.addTriangles(unitTriangle(), m);
    Scene scene = loadText(b.gltfEmbedded());
    const Material& frosted = scene.materials[size_t(m)];
    ASSERT_GE(frosted.transmissionTexture, 0);
    ASSERT_GE(frosted.specularTexture, 0);
    ASSERT_GE(frosted.specularColorTexture, 0);
    EXPECT_NEAR(scene.textures[size_t(frosted.transmissionTexture)].rgba[0], 128.0f / 255.0f, 1e-6f);  // linear
    EXPECT_EQ(frosted.specularTexture, frosted.transmissionTexture);  // the same linear image, converted once
    EXPECT_NEAR(scene.textures[size_t(frosted.specularColorTexture)].rgba[0], 0.2158605f, 1e-6f);  // sRGB
    const glm::mat3& uv = scene.textures[size_t(frosted.specularColorTexture)].uvTransform;
    EXPECT_EQ(uv * glm::vec3(0.25f, 0.5f, 1.0f), glm::vec3(0.5f, 1.0f, 1.0f));
    EXPECT_FALSE(hasWarning(scene, "ignored")) << scene.warnings.front();
    // Without a transmission or specular factor there is nothing for them to scale.
    Scene none = withMaterial({{"pbrMetallicRoughness", pbr(0, 0.5)},
                               {"extensions", {{"KHR_materials_specular", {{"specularFactor", 0.0},
                                                                           {"specularTexture", {{"index", 7}}}}}}}});
    EXPECT_EQ(none.materials[1].specularTexture, -1);
}

// One image under two transforms is two textures but one decode: the second copies
// the first's texels and says so (Texture::texelsOf), so the device keeps them once;
// in the other colour space it is decoded anew.
TEST(GltfLoader, AnImageUsedTwiceIsDecodedOnce) {
    GltfBuilder b;
    const auto png = test::pngRgb(1, 1, {{128, 64, 32}});
    b.doc()["images"] = {{{"uri", "data:image/png;base64," + test::base64(png)}}};
    b.doc()["textures"] = {{{"source", 0}}};
    const nlohmann::json scaled = {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"scale", {2, 2}}}}}}};
    const int m = b.addMaterial(
        {{"pbrMetallicRoughness", {{"metallicFactor", 0}, {"baseColorTexture", {{"index", 0}}},
                                   {"metallicRoughnessTexture", {{"index", 0}}}}},
         {"emissiveFactor", {1, 1, 1}},
         {"emissiveTexture", scaled}});
    b.doc()["extensionsUsed"] = {"KHR_texture_transform"};
    b.addTriangles(unitTriangle(), m);
    Scene scene = loadText(b.gltfEmbedded());
    const Material& mat = scene.materials[size_t(m)];
    ASSERT_GE(mat.baseColorTexture, 0);
    ASSERT_GE(mat.emissiveTexture, 0);
    ASSERT_NE(mat.emissiveTexture, mat.baseColorTexture);  // another transform: another texture
    const Texture& base = scene.textures[size_t(mat.baseColorTexture)];
    const Texture& emissive = scene.textures[size_t(mat.emissiveTexture)];
    EXPECT_EQ(base.texelsOf, -1);
    EXPECT_EQ(emissive.texelsOf, mat.baseColorTexture);
    EXPECT_EQ(emissive.rgba, base.rgba);
    EXPECT_EQ(emissive.uvTransform * glm::vec3(0.25f, 0.5f, 1.0f), glm::vec3(0.5f, 1.0f, 1.0f));
    // metallicRoughness reads the image linear: decoded again, its own texels.
    EXPECT_EQ(scene.textures[size_t(mat.metallicRoughnessTexture)].texelsOf, -1);
    EXPECT_NEAR(scene.textures[size_t(mat.metallicRoughnessTexture)].rgba[0], 128.0f / 255.0f, 1e-6f);
}

TEST(GltfLoader, ReadsAlphaModeCutoffAndAlpha) {
    Scene masked = withMaterial({{"name", "leaf"},
                                 {"alphaMode", "MASK"},
                                 {"alphaCutoff", 0.3},
                                 {"pbrMetallicRoughness", pbr(0, 1, {1.0, 1.0, 1.0, 0.6})}});
    const Material& leaf = masked.materials[1];
    EXPECT_EQ(leaf.alphaMode, Material::AlphaMode::kMask);
    EXPECT_EQ(leaf.alphaCutoff, 0.3f);
    EXPECT_EQ(leaf.alpha, 0.6f);
    EXPECT_TRUE(masked.warnings.empty()) << masked.warnings.front();
    Scene defaults = withMaterial({{"alphaMode", "MASK"}, {"pbrMetallicRoughness", pbr(0, 1)}});
    EXPECT_EQ(defaults.materials[1].alphaCutoff, 0.5f);  // glTF's default
    Scene opaque = withMaterial({{"pbrMetallicRoughness", pbr(0, 1, {1.0, 1.0, 1.0, 0.6})}});
    EXPECT_FALSE(opaque.materials[1].alphaTested());  // OPAQUE ignores alpha, as glTF says
    Scene lamp = withMaterial({{"name", "lamp"}, {"alphaMode", "BLEND"}, {"emissiveFactor", {1, 1, 1}},
                               {"pbrMetallicRoughness", pbr(0, 1)}});
    EXPECT_EQ(lamp.materials[1].alphaMode, Material::AlphaMode::kBlend);
    EXPECT_TRUE(lamp.warnings.empty()) << lamp.warnings.front();  // alpha on emitters is modelled
}

// A unit quad in z = 0 (counter-clockwise from +z, no normals) with a normal texture of
// scale 0.5; u runs along +x and v along -y, so the image's up is +y. `tangent` (xyzw)
// becomes its TANGENT attribute when given; `node` places it.
Scene normalMappedQuad(std::optional<glm::vec4> tangent, json node = json::object()) {
    GltfBuilder b;
    const auto png = test::pngRgb(1, 1, {{128, 128, 255}});
    b.doc()["images"] = {{{"uri", "data:image/png;base64," + test::base64(png)}}};
    b.doc()["textures"] = {{{"source", 0}}};
    const int m = b.addMaterial({{"name", "bumps"},
                                 {"normalTexture", {{"index", 0}, {"scale", 0.5}}},
                                 {"pbrMetallicRoughness", pbr(0, 1)}});
    const int mesh = b.addMesh(b.addVec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}),
                               b.addIndices({0, 1, 2, 0, 2, 3}), m);
    json& attributes = b.doc()["meshes"][size_t(mesh)]["primitives"][0]["attributes"];
    attributes["TEXCOORD_0"] = b.addVec2({{0, 1}, {1, 1}, {1, 0}, {0, 0}});
    if (tangent) {
        std::vector<float> t;
        for (int i = 0; i < 4; ++i) t.insert(t.end(), {tangent->x, tangent->y, tangent->z, tangent->w});
        attributes["TANGENT"] = b.addFloats(t, "VEC4");
    }
    node["mesh"] = mesh;
    b.addNode(node);
    b.addTriangles({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}});  // the emissive one keeps it lit
    return loadText(b.gltfEmbedded());
}

// The tangent frames of the quad's six vertices (the first two triangles).
void expectTangents(const Scene& scene, glm::vec4 expected) {
    ASSERT_GE(scene.tangents.size(), 6u);
    for (size_t v = 0; v < 6; ++v) {
        EXPECT_NEAR(glm::distance(glm::vec3(scene.tangents[v]), glm::vec3(expected)), 0.0f, 1e-6f) << "vertex " << v;
        EXPECT_EQ(scene.tangents[v].w, expected.w) << "vertex " << v;
    }
}

TEST(GltfLoader, ReadsNormalTexturesWithTheirScale) {
    Scene scene = normalMappedQuad(std::nullopt);
    const Material& bumps = scene.materials[1];
    ASSERT_GE(bumps.normalTexture, 0);
    EXPECT_EQ(bumps.normalScale, 0.5f);
    EXPECT_EQ(scene.textures[size_t(bumps.normalTexture)].rgba[0], 128.0f / 255.0f);  // linear, not sRGB
    EXPECT_FALSE(hasWarning(scene, "normalTexture")) << scene.warnings.front();
    // The emissive triangle without a normal map has a zero tangent.
    ASSERT_EQ(scene.tangents.size(), scene.normals.size());
    EXPECT_EQ(scene.tangents.back(), glm::vec4(0.0f));
}

TEST(GltfLoader, GeneratesTangentsAlongPlusUWhereTheFileHasNone) {
    // +u is +x; the bitangent w cross(n, t) = cross(+z, +x) = +y is the image's up: w = +1.
    expectTangents(normalMappedQuad(std::nullopt), glm::vec4(1, 0, 0, 1));
}

TEST(GltfLoader, KeepsTheFilesTangents) {
    expectTangents(normalMappedQuad(glm::vec4(0, 1, 0, -1)), glm::vec4(0, 1, 0, -1));
}

TEST(GltfLoader, MirroringTransformsKeepTheBitangentOnTheImagesUp) {
    // Mirrored in x: +u runs along -x, the image's up stays +y, and the normal stays +z
    // (the winding is swapped), so cross(n, t) = cross(+z, -x) = -y needs w = -1.
    const json mirror = {{"scale", {-1, 1, 1}}};
    expectTangents(normalMappedQuad(std::nullopt, mirror), glm::vec4(-1, 0, 0, -1));
    expectTangents(normalMappedQuad(glm::vec4(1, 0, 0, 1), mirror), glm::vec4(-1, 0, 0, -1));
}

TEST(GltfLoader, ConvertsPunctualLightsFromPhotometricUnits) {
    GltfBuilder b;
    b.addTriangles(unitTriangle(), b.addMaterial({{"pbrMetallicRoughness", pbr(0, 1)}}));
    b.doc()["extensionsUsed"] = {"KHR_lights_punctual"};
    b.doc()["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"},
         {"name", "bulb"},
         {"intensity", 683.0},
         {"color", {1.0, 0.5, 0.25}}},
        {{"type", "spot"},
         {"intensity", 1366.0},
         {"range", 10.0},
         {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}},
        {{"type", "directional"}, {"intensity", 68.3}}};
    const double s = std::sqrt(0.5);
    b.addNode({{"translation", {1, 2, 3}},
               {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    // A quarter turn about x makes the local -z point down -y.
    b.addNode({{"translation", {0, 5, 0}},
               {"rotation", {-s, 0, 0, s}},
               {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    b.addNode({{"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}});
    Scene scene = loadText(b.gltfEmbedded());
    ASSERT_EQ(scene.lights.size(), 3u);
    EXPECT_EQ(scene.lights[0].type, PunctualLight::Type::kPoint);
    EXPECT_EQ(scene.lights[0].intensity,
              glm::vec3(1.0f, 0.5f, 0.25f));  // 683 cd -> 1 W/sr
    EXPECT_EQ(scene.lights[0].position, glm::vec3(1, 2, 3));
    EXPECT_EQ(scene.lights[1].type, PunctualLight::Type::kSpot);
    EXPECT_EQ(scene.lights[1].intensity, glm::vec3(2.0f));
    EXPECT_NEAR(scene.lights[1].direction.y, -1.0f, 1e-6);
    EXPECT_NEAR(scene.lights[1].innerConeAngle, 0.2f, 1e-7);
    EXPECT_NEAR(scene.lights[1].outerConeAngle, 0.5f, 1e-7);
    EXPECT_EQ(scene.lights[2].type, PunctualLight::Type::kDirectional);
    EXPECT_NEAR(scene.lights[2].intensity.x, 0.1f, 1e-7);  // lux -> W/m^2
    EXPECT_EQ(scene.lights[2].direction, glm::vec3(0, 0, -1));
    EXPECT_TRUE(hasWarning(scene, "light 1: range 10 ignored (inverse-square falloff)"));
    EXPECT_FALSE(hasWarning(scene, "no lights"));
}

TEST(GltfLoader, RefusesOutOfRangeLightIndex) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    b.addNode({{"extensions", {{"KHR_lights_punctual", {{"light", 4}}}}}});
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "light index missing or out of range");
}

TEST(GltfLoader, ReadsPerspectiveCamerasWithoutScaleAndSkipsOrthographic) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    b.doc()["cameras"] = {
        {{"type", "orthographic"},
         {"name", "plan"},
         {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}},
        {{"type", "perspective"},
         {"name", "main"},
         {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
    b.addNode({{"camera", 0}});
    const int camera = b.addNode(
        {{"camera", 1}, {"scale", {3, 3, 3}}, {"translation", {0, 0, 4}}}, false);
    b.addNode({{"children", {camera}}, {"translation", {1, 0, 0}}});
    Scene scene = loadText(b.gltfEmbedded());
    ASSERT_EQ(scene.cameras.size(), 1u);
    const Camera& c = scene.cameras[0];
    EXPECT_EQ(c.name, "main");
    EXPECT_EQ(c.yfov, 0.5f);
    EXPECT_EQ(c.aspectRatio, 0.0f);
    EXPECT_FALSE(c.isDefault);
    EXPECT_EQ(glm::vec3(c.worldFromCamera[3]), glm::vec3(1, 0, 4));
    for (int axis = 0; axis < 3; ++axis)
        EXPECT_NEAR(glm::length(glm::vec3(c.worldFromCamera[axis])), 1.0f, 1e-6);
    EXPECT_TRUE(hasWarning(scene,
                           "camera 'plan' is orthographic: only perspective cameras are "
                           "supported, skipped"));
}

TEST(GltfLoader, RefusesNonFiniteMaterialFactors) {
    GltfBuilder b;
    b.addTriangles(unitTriangle(),
                   b.addMaterial({{"name", "bad"}, {"emissiveFactor", {1, -1, 0}}}));
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()),
                       "material 'bad': emissiveFactor -1 is negative");
}

}  // namespace
}  // namespace pf
