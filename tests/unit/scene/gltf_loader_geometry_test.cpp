// Node transforms, primitive modes, index types, and the repair of bad triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "gltf_test_builder.h"

namespace pf {
namespace {

using test::GltfBuilder;
using test::hasWarning;
using test::loadText;
using test::unitTriangle;

void expectNear(const glm::vec3& a, const glm::vec3& b, float tolerance = 1e-5f) {
    EXPECT_NEAR(glm::distance(a, b), 0.0f, tolerance) << a.x << "," << a.y << "," << a.z;
}

glm::vec3 geometricNormal(const Scene& s, size_t t) {
    const glm::vec3* p = &s.positions[3 * t];
    return glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
}

TEST(GltfLoader, FlattensNestedTrsTransforms) {
    GltfBuilder b;
    const int mesh = b.addMesh(b.addVec3(unitTriangle()));
    // child: scale 2, then a quarter turn about z; parent: translate by (10, 0, 0).
    const double s = std::sqrt(0.5);
    const int child = b.addNode(
        {{"mesh", mesh}, {"rotation", {0, 0, s, s}}, {"scale", {2, 2, 2}}}, false);
    b.addNode({{"translation", {10, 0, 0}}, {"children", {child}}});
    Scene scene = loadText(b.gltfEmbedded());
    ASSERT_EQ(scene.triangleCount(), 1u);
    expectNear(scene.positions[0], {10, 0, 0});
    expectNear(scene.positions[1], {10, 2, 0});  // (1,0,0) -> scaled -> rotated to +y
    expectNear(scene.positions[2], {8, 0, 0});   // (0,1,0) -> (0,2,0) -> (-2,0,0)
    expectNear(scene.normals[0], {0, 0, 1});
}

TEST(GltfLoader, AppliesColumnMajorMatrix) {
    GltfBuilder b;
    const int mesh = b.addMesh(b.addVec3(unitTriangle()));
    b.addNode(
        {{"mesh", mesh}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}}});
    Scene scene = loadText(b.gltfEmbedded());
    expectNear(scene.positions[1], {2, 2, 3});
}

TEST(GltfLoader, NegativeScaleFlipsWindingSoNormalsStayOutward) {
    GltfBuilder b;
    const std::vector<glm::vec3> normals(3, glm::vec3(0, 0, 1));
    const int mesh = b.addMesh(b.addVec3(unitTriangle()), -1, 0, 4, b.addVec3(normals));
    b.addNode({{"mesh", mesh}, {"scale", {-1, 1, 1}}});
    Scene scene = loadText(b.gltfEmbedded());
    ASSERT_EQ(scene.triangleCount(), 1u);
    // Mirrored in x, the triangle still faces +z, and so do its shading normals.
    expectNear(geometricNormal(scene, 0), {0, 0, 1});
    expectNear(scene.normals[0], {0, 0, 1});
    EXPECT_EQ(scene.hasVertexNormals[0], 1);
}

TEST(GltfLoader, TransformsNormalsByInverseTranspose) {
    GltfBuilder b;
    // A triangle in the plane x + y = const, normal (1, 1, 0)/sqrt 2; squash y by 0.5.
    const std::vector<glm::vec3> p = {{1, 0, 0}, {0, 1, 0}, {1, 0, 1}};
    const glm::vec3 n = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
    const int mesh = b.addMesh(b.addVec3(p), -1, 0, 4, b.addVec3({n, n, n}));
    b.addNode({{"mesh", mesh}, {"scale", {1, 0.5, 1}}});
    Scene scene = loadText(b.gltfEmbedded());
    expectNear(scene.normals[0], geometricNormal(scene, 0));
}

TEST(GltfLoader, ConvertsTriangleStripsAndFans) {
    const std::vector<glm::vec3> strip = {
        {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}};
    const std::vector<glm::vec3> fan = {
        {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}};
    for (auto [mode, vertices] : {std::pair{5, strip}, std::pair{6, fan}}) {
        SCOPED_TRACE(mode);
        GltfBuilder b;
        b.addNode({{"mesh", b.addMesh(b.addVec3(vertices), -1, 0, mode)}});
        Scene scene = loadText(b.gltfEmbedded());
        ASSERT_EQ(scene.triangleCount(), 3u);
        for (size_t t = 0; t < 3; ++t) expectNear(geometricNormal(scene, t), {0, 0, 1});
        EXPECT_EQ(scene.hasVertexNormals[0], 0);  // none in the file: geometric
        expectNear(scene.normals[0], {0, 0, 1});
    }
}

TEST(GltfLoader, ReadsEveryIndexTypeAndUnindexedPrimitives) {
    const std::vector<glm::vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (int type : {test::kUnsignedByte, test::kUnsignedShort, test::kUnsignedInt}) {
        GltfBuilder b;
        const int indices = b.addIndices({0, 1, 2, 0, 2, 3}, type);
        b.addNode({{"mesh", b.addMesh(b.addVec3(quad), indices)}});
        Scene scene = loadText(b.gltfEmbedded());
        ASSERT_EQ(scene.triangleCount(), 2u) << type;
        expectNear(scene.positions[5], {0, 1, 0});
    }
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    EXPECT_EQ(loadText(b.gltfEmbedded()).triangleCount(), 1u);
}

TEST(GltfLoader, SkipsPointsAndLinesWithAWarning) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    b.addNode({{"mesh", b.addMesh(b.addVec3(unitTriangle()), -1, 0, 0)}});
    b.addNode({{"mesh", b.addMesh(b.addVec3(unitTriangle()), -1, 0, 1)}});
    Scene scene = loadText(b.gltfEmbedded());
    EXPECT_EQ(scene.triangleCount(), 1u);
    EXPECT_TRUE(hasWarning(scene, "skipped 2 primitives of mode POINTS/LINES"));
}

TEST(GltfLoader, DropsNanAndInfTrianglesWithOneCountedWarning) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<glm::vec3> p = unitTriangle();
    for (glm::vec3 bad :
         {glm::vec3(nan, 0, 0), glm::vec3(0, inf, 0), glm::vec3(0, 0, -inf)}) {
        p.insert(p.end(), {glm::vec3(0, 0, 0), bad, glm::vec3(0, 1, 0)});
    }
    GltfBuilder b;
    b.addTriangles(p);
    Scene scene = loadText(b.gltfEmbedded());
    EXPECT_EQ(scene.triangleCount(), 1u);
    EXPECT_TRUE(hasWarning(scene, "dropped 3 triangles with NaN/Inf vertices"));
    EXPECT_EQ(scene.warnings.size(), 1u);
    EXPECT_TRUE(std::isfinite(scene.bounds.max.x));
}

TEST(GltfLoader, DropsZeroAreaTrianglesWithOneCountedWarning) {
    std::vector<glm::vec3> p = unitTriangle();
    p.insert(p.end(), {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});               // a point
    p.insert(p.end(), {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});               // collinear
    p.insert(p.end(), {{0, 0, 0}, {1e-3f, 0, 0}, {2e-3f, 1e-12f, 0}});  // sliver
    GltfBuilder b;
    b.addTriangles(p);
    Scene scene = loadText(b.gltfEmbedded());
    EXPECT_EQ(scene.triangleCount(), 1u);
    EXPECT_TRUE(hasWarning(scene, "dropped 3 zero-area triangles"));
}

TEST(GltfLoader, KeepsTinyButWellShapedTriangles) {
    GltfBuilder b;
    std::vector<glm::vec3> p = unitTriangle();
    for (auto& v : p) v *= 1e-4f;
    b.addTriangles(p);
    EXPECT_EQ(loadText(b.gltfEmbedded()).triangleCount(), 1u);
}

TEST(GltfLoader, ReplacesZeroAndNanNormalsByTheGeometricNormal) {
    GltfBuilder b;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const int normals = b.addVec3({{0, 0, 0}, {nan, 0, 0}, {0, 0, 2}});
    b.addNode({{"mesh", b.addMesh(b.addVec3(unitTriangle()), -1, 0, 4, normals)}});
    Scene scene = loadText(b.gltfEmbedded());
    for (int k = 0; k < 3; ++k) expectNear(scene.normals[size_t(k)], {0, 0, 1});
    EXPECT_TRUE(hasWarning(scene, "replaced 2 zero-length or NaN vertex normals"));
}

TEST(GltfLoader, UsesAllRootNodesWhenThereIsNoScene) {
    GltfBuilder b;
    const int mesh = b.addMesh(b.addVec3(unitTriangle()));
    const int child = b.addNode({{"mesh", mesh}}, false);
    b.addNode({{"mesh", mesh}, {"children", {child}}}, false);
    b.doc().erase("scene");
    b.doc().erase("scenes");
    EXPECT_EQ(loadText(b.gltfEmbedded()).triangleCount(), 2u);
}

// A mesh under several nodes is flattened into one copy a node; the copies after the
// first are counted, so that info can say what flattening costs.
TEST(GltfLoader, CountsTheTrianglesThatInstancingCopies) {
    GltfBuilder b;
    std::vector<glm::vec3> two = unitTriangle();
    for (const glm::vec3& p : unitTriangle()) two.push_back(p + glm::vec3(0, 0, 1));
    const int shared = b.addMesh(b.addVec3(two));         // 2 triangles, under 3 nodes
    const int single = b.addMesh(b.addVec3(unitTriangle()));  // under 1 node
    for (int i = 0; i < 3; ++i) b.addNode({{"mesh", shared}, {"translation", {3.0 * i, 0, 0}}});
    b.addNode({{"mesh", single}, {"translation", {0, 5, 0}}});
    const Scene scene = loadText(b.gltfEmbedded());
    EXPECT_EQ(scene.triangleCount(), 7u);
    EXPECT_EQ(scene.instancing.meshesUnderSeveralNodes, 1u);
    EXPECT_EQ(scene.instancing.copiedTriangles, 4u);
}

// Scene::nodeIndex names each triangle's glTF node (the objectIndex render pass), the
// copies of an instanced mesh each their own node.
TEST(GltfLoader, EachTriangleKnowsItsNode) {
    GltfBuilder b;
    std::vector<glm::vec3> two = unitTriangle();
    for (const glm::vec3& p : unitTriangle()) two.push_back(p + glm::vec3(0, 0, 1));
    const int shared = b.addMesh(b.addVec3(two));
    const int single = b.addMesh(b.addVec3(unitTriangle()));
    std::vector<uint32_t> nodes;
    for (int i = 0; i < 2; ++i)
        nodes.push_back(uint32_t(b.addNode({{"mesh", shared}, {"translation", {3.0 * i, 0, 0}}})));
    nodes.push_back(uint32_t(b.addNode({{"mesh", single}, {"translation", {0, 5, 0}}})));
    const Scene scene = loadText(b.gltfEmbedded());
    EXPECT_EQ(scene.nodeIndex, (std::vector<uint32_t>{nodes[0], nodes[0], nodes[1], nodes[1], nodes[2]}));
}

TEST(GltfLoader, RefusesNodeCycles) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    const int a = b.addNode({{"children", {2}}});
    b.addNode({{"children", {a}}}, false);
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "node cycle");
}

TEST(GltfLoader, RefusesHierarchiesThatExpandExponentially) {
    GltfBuilder b;
    const int mesh = b.addMesh(b.addVec3(unitTriangle()));
    int below = b.addNode({{"mesh", mesh}}, false);
    for (int level = 0; level < 24; ++level)
        below = b.addNode({{"children", {below, below}}}, false);
    b.doc()["scenes"][0]["nodes"] = {below};
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "node instances");
}

TEST(GltfLoader, EnforcesTheTriangleLimit) {
    GltfBuilder b;
    const int mesh = b.addMesh(b.addVec3(unitTriangle()));
    for (int i = 0; i < 5; ++i) b.addNode({{"mesh", mesh}});
    LoadOptions options;
    options.maxTriangles = 4;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded(), options), "more than 4 triangles");
}

// The material's set is TEXCOORD_1: named by the textureInfo's texCoord, or by
// KHR_texture_transform's texCoord, which overrides it.
void readsNormalizedTexCoordsOfSetOne(const nlohmann::json& baseColorTexture) {
    GltfBuilder b;
    const auto png = test::pngRgb(1, 1, {{255, 255, 255}});
    b.doc()["images"] = {{{"uri", "data:image/png;base64," + test::base64(png)}}};
    b.doc()["textures"] = {{{"source", 0}}};
    const int material =
        b.addMaterial({{"pbrMetallicRoughness",
                        {{"metallicFactor", 0},
                         {"baseColorTexture", baseColorTexture}}}});
    // TEXCOORD_1 as normalized unsigned bytes: 0, 255, 51 -> 0, 1, 0.2.
    const std::vector<uint8_t> bytes = {0, 0, 255, 0, 51, 255, 0, 0};
    b.bin().insert(b.bin().end(), 0);  // misalign on purpose, then pad back
    while (b.bin().size() % 4) b.bin().push_back(0);
    const size_t offset = b.bin().size();
    b.bin().insert(b.bin().end(), bytes.begin(), bytes.end());
    b.doc()["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", 6}});
    b.doc()["accessors"].push_back({{"bufferView", b.doc()["bufferViews"].size() - 1},
                                    {"componentType", test::kUnsignedByte},
                                    {"normalized", true},
                                    {"count", 3},
                                    {"type", "VEC2"}});
    const size_t texCoords = b.doc()["accessors"].size() - 1;
    const int mesh = b.addMesh(b.addVec3(unitTriangle()), -1, material);
    b.doc()["meshes"][mesh]["primitives"][0]["attributes"]["TEXCOORD_1"] = texCoords;
    b.addNode({{"mesh", mesh}});
    b.addTriangles({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}});  // emissive, so the scene is lit
    Scene scene = loadText(b.gltfEmbedded());
    ASSERT_GE(scene.triangleCount(), 1u);
    EXPECT_EQ(scene.uvs[0], glm::vec2(0, 0));
    EXPECT_EQ(scene.uvs[1], glm::vec2(1, 0));
    EXPECT_NEAR(scene.uvs[2].x, 0.2f, 1e-6);
    EXPECT_EQ(scene.uvs[2].y, 1.0f);
    for (const std::string& w : scene.warnings) EXPECT_EQ(w.find("texCoord"), std::string::npos) << w;
}

TEST(GltfLoader, ReadsNormalizedTexCoordsOfTheMaterialsSet) {
    readsNormalizedTexCoordsOfSetOne({{"index", 0}, {"texCoord", 1}});
    readsNormalizedTexCoordsOfSetOne(
        {{"index", 0}, {"texCoord", 0}, {"extensions", {{"KHR_texture_transform", {{"texCoord", 1}}}}}});
}

// A unit triangle whose material reads TEXCOORD_0 for its baseColor and the set
// `sets` names for each other texture it lists (each the file's one texture, through
// the textureInfo's `texCoord`). TEXCOORD_1 has u along y and v along x, the other way
// round from TEXCOORD_0.
Scene loadUvSets(const std::map<std::string, int>& sets) {
    GltfBuilder b;
    const auto png = test::pngRgb(1, 1, {{255, 255, 255}});
    b.doc()["images"] = {{{"uri", "data:image/png;base64," + test::base64(png)}}};
    b.doc()["textures"] = {{{"source", 0}}};
    nlohmann::json material = {{"pbrMetallicRoughness", {{"metallicFactor", 0}, {"baseColorTexture", {{"index", 0}}}}},
                               {"emissiveFactor", {1, 1, 1}}};
    for (const auto& [key, set] : sets) {
        nlohmann::json& info =
            key == "metallicRoughnessTexture" ? material["pbrMetallicRoughness"][key] : material[key];
        info = {{"index", 0}, {"texCoord", set}};
    }
    const int m = b.addMaterial(material);
    const int mesh = b.addMesh(b.addVec3(unitTriangle()), -1, m);
    auto& attributes = b.doc()["meshes"][mesh]["primitives"][0]["attributes"];
    attributes["NORMAL"] = b.addVec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    attributes["TEXCOORD_0"] = b.addVec2({{0, 0}, {1, 0}, {0, 1}});
    attributes["TEXCOORD_1"] = b.addVec2({{0, 0}, {0, 1}, {1, 0}});
    attributes["TEXCOORD_2"] = b.addVec2({{0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}});
    b.addNode({{"mesh", mesh}});
    return loadText(b.gltfEmbedded());
}

TEST(GltfLoader, AMaterialsTexturesReadTwoUvSets) {
    const Scene scene = loadUvSets({{"emissiveTexture", 1}, {"normalTexture", 1}});
    ASSERT_EQ(scene.triangleCount(), 1u);
    const Material& m = scene.materials[scene.materialIndex[0]];
    ASSERT_GE(m.baseColorTexture, 0);
    ASSERT_GE(m.emissiveTexture, 0);
    ASSERT_GE(m.normalTexture, 0);
    EXPECT_FALSE(scene.textures[size_t(m.baseColorTexture)].secondUvSet);
    EXPECT_TRUE(scene.textures[size_t(m.emissiveTexture)].secondUvSet);
    EXPECT_TRUE(scene.textures[size_t(m.normalTexture)].secondUvSet);
    ASSERT_EQ(scene.uvs1.size(), scene.uvs.size());
    EXPECT_EQ(scene.uvs[1], glm::vec2(1, 0));
    EXPECT_EQ(scene.uvs1[1], glm::vec2(0, 1));
    EXPECT_EQ(scene.uvs1[2], glm::vec2(1, 0));
    // The generated tangent is the direction of +u of the set the normal texture
    // reads: TEXCOORD_1's u runs along y.
    ASSERT_EQ(scene.tangents.size(), scene.uvs.size());
    EXPECT_NEAR(scene.tangents[0].y, 1.0f, 1e-5f);
    EXPECT_NEAR(scene.tangents[0].x, 0.0f, 1e-5f);
    for (const std::string& w : scene.warnings) EXPECT_EQ(w.find("TEXCOORD"), std::string::npos) << w;
}

TEST(GltfLoader, AThirdUvSetInOneMaterialIsReadAsTheFirstWithAWarning) {
    // metallicRoughness (read before the emissive texture) takes slot 1 with TEXCOORD_1.
    const Scene scene = loadUvSets({{"metallicRoughnessTexture", 1}, {"emissiveTexture", 2}});
    const Material& m = scene.materials[scene.materialIndex[0]];
    ASSERT_GE(m.emissiveTexture, 0);
    EXPECT_TRUE(scene.textures[size_t(m.metallicRoughnessTexture)].secondUvSet);
    EXPECT_FALSE(scene.textures[size_t(m.emissiveTexture)].secondUvSet);
    bool warned = false;
    for (const std::string& w : scene.warnings)
        warned |= w.find("emissiveTexture reads TEXCOORD_2, a third uv set") != std::string::npos &&
                  w.find("TEXCOORD_0 used") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(GltfLoader, OneUvSetAMaterialKeepsNoSecondArray) {
    const Scene scene = loadUvSets({{"emissiveTexture", 0}});
    EXPECT_TRUE(scene.uvs1.empty());
    const Material& m = scene.materials[scene.materialIndex[0]];
    EXPECT_EQ(m.emissiveTexture, m.baseColorTexture) << "one texture, both sRGB, one set: converted once";
}

}  // namespace
}  // namespace pf
