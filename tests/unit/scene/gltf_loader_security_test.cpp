// The file-access policy: a scene may read only files inside its own folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include "gltf_test_builder.h"
#include "scene/file_access_policy.h"
#include "support/test_paths.h"

namespace pf {
namespace {

namespace fs = std::filesystem;
using test::GltfBuilder;
using test::unitTriangle;

// A scene folder with a valid scene whose buffer URI is replaced by `uri`.
fs::path sceneWithBufferUri(const fs::path& dir, const std::string& uri) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    nlohmann::json doc = b.doc();
    doc["buffers"] = {{{"byteLength", b.bin().size()}, {"uri", uri}}};
    test::writeFile(dir / "scene.gltf", doc.dump());
    return dir / "scene.gltf";
}

TEST(GltfLoader, LoadsExternalBuffersAndImagesInsideTheFolder) {
    const fs::path dir = test::scratchDir("scene");
    GltfBuilder b;
    test::writeFile(dir / "tex.png", test::pngRgb(1, 1, {{255, 0, 0}}));
    b.doc()["images"] = {{{"uri", "tex.png"}}};
    b.doc()["textures"] = {{{"source", 0}}};
    b.doc()["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    b.addTriangles(unitTriangle());
    fs::create_directories(dir / "sub dir");
    const fs::path file = b.writeGltf(dir / "sub dir", "scene");
    fs::rename(dir / "tex.png", dir / "sub dir" / "tex.png");
    Scene scene = loadScene(file);
    EXPECT_EQ(scene.triangleCount(), 1u);
    ASSERT_EQ(scene.textures.size(), 1u);
    EXPECT_EQ(scene.textures[0].rgba[0], 1.0f);
    EXPECT_EQ(scene.sourcePath, file.string());
}

TEST(GltfLoader, RefusesParentDirectoryUris) {
    const fs::path dir = test::scratchDir("scene");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "../../etc/passwd")),
                       "FileAccessPolicy::resolveUri(): URI '../../etc/passwd' refused: "
                       "'..' is not allowed");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "a/../../x.bin")),
                       "'..' is not allowed");
}

TEST(GltfLoader, RefusesAbsolutePathUris) {
    const fs::path dir = test::scratchDir("scene");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "/etc/passwd")),
                       "URI '/etc/passwd' refused: absolute paths are not allowed");
}

TEST(GltfLoader, RefusesSchemesOtherThanData) {
    const fs::path dir = test::scratchDir("scene");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "file:///etc/passwd")),
                       "URI 'file:///etc/passwd' refused: scheme 'file:' is not allowed");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "http://example.com/x.bin")),
                       "scheme 'http:'");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "C:/Windows/x.bin")),
                       "scheme 'C:'");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "data:image/webp;base64,AAAA")),
                       "unsupported data: URI");
}

TEST(GltfLoader, RefusesPercentEncodedEscapes) {
    const fs::path dir = test::scratchDir("scene");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "%2e%2e/%2e%2e/etc/passwd")),
                       "URI '%2e%2e/%2e%2e/etc/passwd' refused: '..' is not allowed");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "%2Fetc%2Fpasswd")),
                       "absolute paths");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "file%3A%2F%2F%2Fetc%2Fpasswd")),
                       "it spells a scheme ('file:') in percent escapes");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "%252e%252e/x")),
                       "percent-encoded twice");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "a%00.bin")), "NUL byte");
}

TEST(GltfLoader, RefusesSymlinksLeadingOutOfTheFolder) {
    const fs::path root = test::scratchDir("root");
    fs::create_directories(root / "scene");
    fs::create_directories(root / "outside");
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    test::writeFile(root / "outside" / "secret.bin", b.bin());
    fs::create_symlink("../outside/secret.bin", root / "scene" / "link.bin");
    fs::create_directory_symlink(root / "outside", root / "scene" / "linkdir");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(root / "scene", "link.bin")),
                       "outside the scene's folder");
    EXPECT_SCENE_ERROR(
        loadScene(sceneWithBufferUri(root / "scene", "linkdir/secret.bin")),
        "outside the scene's folder");
    // A symlink that stays inside is fine.
    test::writeFile(root / "scene" / "real.bin", b.bin());
    fs::create_symlink("real.bin", root / "scene" / "alias.bin");
    EXPECT_EQ(loadScene(sceneWithBufferUri(root / "scene", "alias.bin")).triangleCount(),
              1u);
}

TEST(GltfLoader, RefusesExternalUrisWithoutAFolder) {
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    nlohmann::json doc = b.doc();
    doc["buffers"] = {{{"byteLength", b.bin().size()}, {"uri", "scene.bin"}}};
    EXPECT_SCENE_ERROR(test::loadText(doc.dump()),
                       "URI 'scene.bin' refused: the scene was given without a folder");
    // The fuzzer's entry point still loads self-contained files.
    EXPECT_EQ(test::loadText(b.gltfEmbedded()).triangleCount(), 1u);
    EXPECT_EQ(test::loadBytes(b.glb()).triangleCount(), 1u);
}

TEST(GltfLoader, RefusesAMissingImage) {
    const fs::path dir = test::scratchDir("scene");
    GltfBuilder b;
    b.doc()["images"] = {{{"uri", "missing.png"}}};
    b.doc()["textures"] = {{{"source", 0}}};
    b.doc()["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    b.addTriangles(unitTriangle());
    EXPECT_SCENE_ERROR(
        loadScene(b.writeGltf(dir, "scene")),
        "image 0 ('missing.png') used by material 'glow' could not be loaded");
}

TEST(GltfLoader, RefusesAMissingBuffer) {
    const fs::path dir = test::scratchDir("scene");
    EXPECT_SCENE_ERROR(loadScene(sceneWithBufferUri(dir, "nothing.bin")),
                       "File not found");
}

TEST(GltfLoader, NeverExpandsShellSyntaxInUris) {
    const fs::path dir = test::scratchDir("scene");
    GltfBuilder b;
    b.addTriangles(unitTriangle());
    // Files literally named so: found as themselves, not as $HOME or ~ or a command.
    for (const std::string name : {"$HOME.bin", "~.bin", "$(id).bin"}) {
        test::writeFile(dir / name, b.bin());
        EXPECT_EQ(loadScene(sceneWithBufferUri(dir, name)).triangleCount(), 1u) << name;
    }
}

TEST(GltfLoader, EnforcesTheFileSizeLimitOnExternalFiles) {
    const fs::path dir = test::scratchDir("scene");
    GltfBuilder b;
    std::vector<glm::vec3> many;
    for (int i = 0; i < 100; ++i) {
        for (glm::vec3 p : unitTriangle()) many.push_back(p + glm::vec3(0, 0, float(i)));
    }
    b.addTriangles(many);
    const fs::path file = b.writeGltf(dir, "scene");
    LoadOptions options;
    options.maxFileBytes = fs::file_size(file);  // the .gltf fits, its 3600-byte .bin not
    ASSERT_LT(options.maxFileBytes, 3600u);
    EXPECT_SCENE_ERROR(loadScene(file, options),
                       "over the limit of " + std::to_string(options.maxFileBytes));
    options.maxFileBytes = 20;
    EXPECT_SCENE_ERROR(loadScene(file, options), "(LoadOptions::maxFileBytes)");
    EXPECT_EQ(loadScene(file).triangleCount(), 100u);
}

TEST(FileAccessPolicy, DecodesLikeTinygltf) {
    EXPECT_EQ(decodeUriLikeTinygltf("a%20b+c%2"), "a b c%2");
    EXPECT_EQ(decodeUriLikeTinygltf("%2e%2E"), "..");
}

TEST(FileAccessPolicy, ResolvesInsideTheBase) {
    const fs::path dir = test::scratchDir("base");
    FileAccessPolicy policy(dir, 1000);
    EXPECT_EQ(policy.resolveUri("x/y.bin"), fs::weakly_canonical(dir) / "x" / "y.bin");
    EXPECT_TRUE(policy.resolveUri("data:application/octet-stream;base64,AAAA").empty());
    EXPECT_SCENE_ERROR(policy.resolveUri("."), "outside the scene's folder");
    std::vector<unsigned char> out;
    std::string error;
    EXPECT_FALSE(policy.readAllowedFile("/etc/passwd", &out, &error));
    EXPECT_FALSE(policy.readAllowedFile("relative.bin", &out, &error));
}

}  // namespace
}  // namespace pf
