// Small glTF documents assembled inside tests: the adversarial inputs of the loader
// tests are made here rather than committed as binary files. One buffer; accessors
// are appended from plain values; the document is reachable as JSON for the test to
// corrupt before it is serialised (embedded data: URI, external .bin, or .glb).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/error.h"
#include "scene/gltf_loader.h"

// Runs statement, expecting a pf::SceneError whose message contains part.
#define EXPECT_SCENE_ERROR(statement, part)                                          \
    do {                                                                             \
        try {                                                                        \
            statement;                                                               \
            ADD_FAILURE() << "no SceneError; expected one saying: " << (part);       \
        } catch (const ::pf::SceneError& sceneError_) {                              \
            EXPECT_NE(std::string(sceneError_.what()).find(part), std::string::npos) \
                << sceneError_.what();                                               \
        }                                                                            \
    } while (0)

namespace pf::test {

constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;

class GltfBuilder {
public:
    // An asset, one scene, and material 0: an emissive grey (so scenes have a light).
    GltfBuilder();

    nlohmann::json& doc() { return m_doc; }
    std::vector<uint8_t>& bin() { return m_bin; }

    int addVec3(const std::vector<glm::vec3>& values);
    int addVec2(const std::vector<glm::vec2>& values);
    int addIndices(const std::vector<uint32_t>& values, int componentType = kUnsignedInt);
    // Float components of type "SCALAR", "VEC3" or "VEC4" (animation keyframes).
    int addFloats(const std::vector<float>& values, const char* type);
    // Raw little-endian bytes as an accessor of count elements (normalized integers).
    int addRaw(const std::vector<uint8_t>& bytes, int componentType, size_t count, const char* type,
               bool normalized);
    // An animation of one sampler and one channel targeting node's path; returns its index.
    int addAnimation(int node, const std::string& path, const std::vector<float>& times,
                     const std::vector<float>& values, const std::string& interpolation = "LINEAR");
    int addMaterial(nlohmann::json material);
    // A mesh of one primitive; indices -1 for none, material -1 for none.
    int addMesh(int position, int indices = -1, int material = 0, int mode = 4,
                int normal = -1);
    // A node; listed in the scene when root.
    int addNode(nlohmann::json node, bool root = true);
    // Mesh of triangles (positions only, non-indexed) on a root node; returns the node.
    int addTriangles(const std::vector<glm::vec3>& positions, int material = 0);

    std::string gltfEmbedded() const;  // buffer as a data: URI
    std::vector<uint8_t> glb() const;
    // Writes <dir>/<stem>.gltf with its buffer in <dir>/<stem>.bin.
    std::filesystem::path writeGltf(const std::filesystem::path& dir,
                                    const std::string& stem) const;

private:
    int addView(const void* data, size_t bytes);
    int addAccessor(int view, int componentType, size_t count, const char* type);

    nlohmann::json m_doc;
    std::vector<uint8_t> m_bin;
};

// One triangle in the z = 0 plane, counter-clockwise seen from +z.
std::vector<glm::vec3> unitTriangle();

Scene loadText(const std::string& gltf, const LoadOptions& options = {});
Scene loadBytes(const std::vector<uint8_t>& bytes, const LoadOptions& options = {});
std::string base64(const std::vector<uint8_t>& bytes);
// An 8-bit RGB PNG (stored deflate), pixel(x, y) -> rgb.
std::vector<uint8_t> pngRgb(int width, int height,
                            const std::vector<glm::u8vec3>& pixels);
bool hasWarning(const Scene& scene, const std::string& part);
void writeFile(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);
void writeFile(const std::filesystem::path& path, const std::string& text);

}  // namespace pf::test
