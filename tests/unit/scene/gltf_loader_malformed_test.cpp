// Malformed and out-of-range input: each is a SceneError with a message that says what
// is wrong, never a crash or an out-of-bounds read.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "gltf_test_builder.h"
#include "scene/camera_selection.h"
#include "support/test_paths.h"

namespace pf {
namespace {

using test::GltfBuilder;
using test::loadBytes;
using test::loadText;
using test::unitTriangle;

std::vector<uint8_t> readAll(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(GltfLoader, RefusesMalformedJson) {
    EXPECT_SCENE_ERROR(loadText("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ }"),
                       "GltfLoader::preflightGltfJson(): malformed JSON");
    EXPECT_SCENE_ERROR(loadText(""), "malformed JSON");
    EXPECT_SCENE_ERROR(loadText("[]"), "tinygltf refused the file");
    EXPECT_SCENE_ERROR(loadText("{\"asset\": {\"version\": \"1.0\"}}"),
                       "glTF version '1.0' is not supported");
}

TEST(GltfLoader, RefusesDeeplyNestedJson) {
    std::string deep = "{\"asset\":{\"version\":\"2.0\"},\"extras\":";
    for (int i = 0; i < 100000; ++i) deep += '[';
    for (int i = 0; i < 100000; ++i) deep += ']';
    deep += '}';
    EXPECT_SCENE_ERROR(loadText(deep), "JSON nested deeper than 64 levels");
}

TEST(GltfLoader, SurvivesEveryTruncationOfAGlb) {
    const std::vector<uint8_t> glb = readAll(test::scenePath("cornell_box.glb"));
    ASSERT_GT(glb.size(), 1000u);
    for (size_t length = 0; length < glb.size(); ++length) {
        // An exactly sized copy, so that the address sanitizer sees any read past it.
        const std::vector<uint8_t> prefix(glb.begin(),
                                          glb.begin() + std::ptrdiff_t(length));
        EXPECT_THROW(loadBytes(prefix), SceneError) << length;
    }
    EXPECT_SCENE_ERROR(
        loadBytes({glb.begin(), glb.begin() + 100}),
        "GltfLoader::parseGlbContainer(): invalid .glb: truncated: the header says");
    EXPECT_EQ(loadBytes(glb).triangleCount(), 36u);
}

TEST(GltfLoader, RefusesGlbWithBadChunks) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    std::vector<uint8_t> glb = b.glb();
    std::vector<uint8_t> version = glb;
    version[4] = 1;
    EXPECT_SCENE_ERROR(loadBytes(version), "container version 1");
    std::vector<uint8_t> jsonTooLong = glb;
    jsonTooLong[13] = 0xff;
    EXPECT_SCENE_ERROR(loadBytes(jsonTooLong), "JSON chunk of");
    // The BIN chunk claims 4 bytes more than remain (tinygltf 2.7.0 would read them).
    std::vector<uint8_t> binTooLong = glb;
    const size_t binHeader = 20 + (size_t(glb[12]) | size_t(glb[13]) << 8);
    binTooLong[binHeader] += 4;
    EXPECT_SCENE_ERROR(loadBytes(binTooLong), "BIN chunk of");
}

TEST(GltfLoader, RefusesBufferIndexOutOfRange) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    b.doc()["bufferViews"][0]["buffer"] = 5;
    EXPECT_SCENE_ERROR(
        loadText(b.gltfEmbedded()),
        "accessor 0 (POSITION of mesh 0 primitive 0): bufferView 0 names buffer 5, "
        "out of range (1 buffers)");
}

TEST(GltfLoader, RefusesAccessorsPastTheEndOfTheirData) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    nlohmann::json doc = b.doc();
    b.doc()["accessors"][0]["count"] = 4;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()),
                       "4 elements of 12 bytes, stride 12, from offset 0 "
                       "exceed bufferView 0 of 36 bytes");
    b.doc() = doc;
    b.doc()["accessors"][0]["byteOffset"] = 4;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "exceed bufferView 0");
    b.doc() = doc;
    b.doc()["bufferViews"][0]["byteLength"] = 4000;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()),
                       "bufferView 0 (bytes 0 + 4000) exceeds buffer 0 of 36 bytes");
    b.doc() = doc;
    b.doc()["bufferViews"][0]["byteStride"] = 4;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()),
                       "byteStride 4 is smaller than the element");
    b.doc() = doc;
    b.doc()["accessors"][0]["componentType"] = test::kUnsignedShort;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "unsupported componentType 5123");
    b.doc() = doc;
    b.doc()["accessors"][0]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
        {"values", {{"bufferView", 0}}}};
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "sparse accessors are not supported");
    b.doc() = doc;
    b.doc()["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()),
                       "accessor 9 (POSITION of mesh 0 primitive 0): index out of range");
}

TEST(GltfLoader, RefusesIndexValuesBeyondTheVertexCount) {
    GltfBuilder b;
    b.addNode({{"mesh", b.addMesh(b.addVec3(unitTriangle()), b.addIndices({0, 1, 7}))}});
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()),
                       "index value 7 at element 2 is >= the vertex count 3");
}

TEST(GltfLoader, RefusesOutOfRangeReferences) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    nlohmann::json doc = b.doc();
    b.doc()["meshes"][0]["primitives"][0]["material"] = 3;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "material 3 out of range");
    b.doc() = doc;
    b.doc()["nodes"][0]["mesh"] = 2;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "mesh 2 out of range");
    b.doc() = doc;
    b.doc()["nodes"][0]["children"] = {42};
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "names node 42, out of range");
    b.doc() = doc;
    b.doc()["scene"] = 3;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "default scene 3 out of range");
    b.doc() = doc;
    b.doc()["nodes"][0]["camera"] = 0;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "camera 0 out of range");
    b.doc() = doc;
    b.doc()["nodes"][0]["rotation"] = {0, 0, 0, 0};
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "rotation is a zero quaternion");
}

TEST(GltfLoader, RefusesAnEmptyScene) {
    GltfBuilder b;
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "scene has no triangles");
    b.addTriangles({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()),
                       "scene has no triangles left after dropping");
}

TEST(GltfLoader, WarnsWhenTheSceneHasNoLights) {
    GltfBuilder b;
    b.addTriangles(unitTriangle(),
                   b.addMaterial({{"pbrMetallicRoughness", {{"metallicFactor", 0}}}}));
    Scene scene = loadText(b.gltfEmbedded());
    EXPECT_EQ(scene.warnings,
              std::vector<std::string>{"scene has no lights: the image will be black"});
}

TEST(GltfLoader, RefusesCameraIndexOutOfRange) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    EXPECT_SCENE_ERROR(
        selectCamera(scene, 3, 1.0f),
        "selectCamera(): camera index 3 is out of range: the scene has 1 camera");
    EXPECT_SCENE_ERROR(selectCamera(scene, -2, 1.0f), "camera index -2 is out of range");
}

TEST(GltfLoader, RefusesImagesOverThePixelBudget) {
    GltfBuilder b;
    std::vector<glm::u8vec3> pixels(64 * 64, glm::u8vec3(9));
    b.doc()["images"] = {
        {{"uri", "data:image/png;base64," + test::base64(test::pngRgb(64, 64, pixels))}}};
    b.addTriangles(unitTriangle());
    LoadOptions options;
    options.maxTexturePixels = 1000;
    EXPECT_SCENE_ERROR(
        loadText(b.gltfEmbedded(), options),
        "image 0 is 64x64 pixels, over what is left of the texture budget (1000 pixels)");
}

TEST(GltfLoader, RefusesUndecodableImages) {
    GltfBuilder b;
    b.doc()["images"] = {
        {{"uri", "data:image/png;base64," + test::base64({1, 2, 3, 4, 5, 6, 7, 8})}}};
    b.addTriangles(unitTriangle());
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "image 0 is not a PNG or JPEG");
}

TEST(GltfLoader, RefusesImageBufferViewsPastTheirBuffer) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    b.doc()["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", 8}, {"byteLength", 1 << 20}});
    b.doc()["images"] = {{{"bufferView", 1}, {"mimeType", "image/png"}}};
    EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()),
                       "image 0: bufferView 1 (bytes 8 + 1048576) exceeds buffer 0");
}

}  // namespace
}  // namespace pf
