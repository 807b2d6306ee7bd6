#include "gltf_test_builder.h"

#include <zlib.h>

#include <cstring>
#include <fstream>

namespace pf::test {

GltfBuilder::GltfBuilder() {
    m_doc = {{"asset", {{"version", "2.0"}}},
             {"scene", 0},
             {"scenes", {{{"nodes", nlohmann::json::array()}}}},
             {"nodes", nlohmann::json::array()},
             {"meshes", nlohmann::json::array()},
             {"accessors", nlohmann::json::array()},
             {"bufferViews", nlohmann::json::array()},
             {"materials", nlohmann::json::array()}};
    addMaterial({{"name", "glow"},
                 {"pbrMetallicRoughness",
                  {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}, {"metallicFactor", 0.0}}},
                 {"emissiveFactor", {1.0, 1.0, 1.0}}});
}

int GltfBuilder::addView(const void* data, size_t bytes) {
    while (m_bin.size() % 4) m_bin.push_back(0);
    const size_t offset = m_bin.size();
    m_bin.resize(offset + bytes);
    std::memcpy(m_bin.data() + offset, data, bytes);
    m_doc["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    return int(m_doc["bufferViews"].size() - 1);
}

int GltfBuilder::addAccessor(int view, int componentType, size_t count,
                             const char* type) {
    m_doc["accessors"].push_back({{"bufferView", view},
                                  {"componentType", componentType},
                                  {"count", count},
                                  {"type", type}});
    return int(m_doc["accessors"].size() - 1);
}

int GltfBuilder::addVec3(const std::vector<glm::vec3>& v) {
    return addAccessor(addView(v.data(), v.size() * sizeof(glm::vec3)), kFloat, v.size(),
                       "VEC3");
}

int GltfBuilder::addVec2(const std::vector<glm::vec2>& v) {
    return addAccessor(addView(v.data(), v.size() * sizeof(glm::vec2)), kFloat, v.size(),
                       "VEC2");
}

int GltfBuilder::addIndices(const std::vector<uint32_t>& values, int componentType) {
    std::vector<uint8_t> bytes;
    for (uint32_t v : values) {
        const size_t size = componentType == kUnsignedByte    ? 1
                            : componentType == kUnsignedShort ? 2
                                                              : 4;
        for (size_t b = 0; b < size; ++b) bytes.push_back(uint8_t(v >> (8 * b)));
    }
    return addAccessor(addView(bytes.data(), bytes.size()), componentType, values.size(),
                       "SCALAR");
}

int GltfBuilder::addFloats(const std::vector<float>& values, const char* type) {
    const size_t width = std::string(type) == "SCALAR" ? 1 : std::string(type) == "VEC3" ? 3 : 4;
    return addAccessor(addView(values.data(), values.size() * sizeof(float)), kFloat, values.size() / width, type);
}

int GltfBuilder::addRaw(const std::vector<uint8_t>& bytes, int componentType, size_t count, const char* type,
                        bool normalized) {
    const int accessor = addAccessor(addView(bytes.data(), bytes.size()), componentType, count, type);
    if (normalized) m_doc["accessors"][size_t(accessor)]["normalized"] = true;
    return accessor;
}

int GltfBuilder::addAnimation(int node, const std::string& path, const std::vector<float>& times,
                              const std::vector<float>& values, const std::string& interpolation) {
    const int input = addFloats(times, "SCALAR");
    const int output = addFloats(values, path == "rotation" ? "VEC4" : path == "weights" ? "SCALAR" : "VEC3");
    m_doc["animations"].push_back(
        {{"samplers", {{{"input", input}, {"output", output}, {"interpolation", interpolation}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", node}, {"path", path}}}}}}});
    return int(m_doc["animations"].size() - 1);
}

int GltfBuilder::addMaterial(nlohmann::json material) {
    m_doc["materials"].push_back(std::move(material));
    return int(m_doc["materials"].size() - 1);
}

int GltfBuilder::addMesh(int position, int indices, int material, int mode, int normal) {
    nlohmann::json primitive = {{"attributes", {{"POSITION", position}}}, {"mode", mode}};
    if (normal >= 0) primitive["attributes"]["NORMAL"] = normal;
    if (indices >= 0) primitive["indices"] = indices;
    if (material >= 0) primitive["material"] = material;
    m_doc["meshes"].push_back({{"primitives", {primitive}}});
    return int(m_doc["meshes"].size() - 1);
}

int GltfBuilder::addNode(nlohmann::json node, bool root) {
    m_doc["nodes"].push_back(std::move(node));
    const int index = int(m_doc["nodes"].size() - 1);
    if (root) m_doc["scenes"][0]["nodes"].push_back(index);
    return index;
}

int GltfBuilder::addTriangles(const std::vector<glm::vec3>& positions, int material) {
    return addNode({{"mesh", addMesh(addVec3(positions), -1, material)}});
}

std::string GltfBuilder::gltfEmbedded() const {
    nlohmann::json doc = m_doc;
    if (!m_bin.empty()) {  // tinygltf refuses an empty data: URI
        doc["buffers"] = {
            {{"byteLength", m_bin.size()},
             {"uri", "data:application/octet-stream;base64," + base64(m_bin)}}};
    }
    return doc.dump();
}

std::vector<uint8_t> GltfBuilder::glb() const {
    nlohmann::json doc = m_doc;
    doc["buffers"] = {{{"byteLength", m_bin.size()}}};
    std::string text = doc.dump();
    while (text.size() % 4) text += ' ';
    std::vector<uint8_t> bin = m_bin;
    while (bin.size() % 4) bin.push_back(0);
    std::vector<uint8_t> out;
    auto u32 = [&](uint32_t v) {
        for (int b = 0; b < 4; ++b) out.push_back(uint8_t(v >> (8 * b)));
    };
    u32(0x46546C67);
    u32(2);
    u32(uint32_t(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size())));
    u32(uint32_t(text.size()));
    u32(0x4E4F534A);
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
        u32(uint32_t(bin.size()));
        u32(0x004E4942);
        out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
}

std::filesystem::path GltfBuilder::writeGltf(const std::filesystem::path& dir,
                                             const std::string& stem) const {
    nlohmann::json doc = m_doc;
    doc["buffers"] = {{{"byteLength", m_bin.size()}, {"uri", stem + ".bin"}}};
    writeFile(dir / (stem + ".bin"), m_bin);
    writeFile(dir / (stem + ".gltf"), doc.dump());
    return dir / (stem + ".gltf");
}

std::vector<glm::vec3> unitTriangle() { return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}; }

Scene loadBytes(const std::vector<uint8_t>& bytes, const LoadOptions& options) {
    return loadSceneFromMemory(bytes, {}, options);
}

Scene loadText(const std::string& gltf, const LoadOptions& options) {
    return loadBytes(std::vector<uint8_t>(gltf.begin(), gltf.end()), options);
}

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char* kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= bytes[i + 2];
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
    }
    return out;
}

std::vector<uint8_t> pngRgb(int width, int height,
                            const std::vector<glm::u8vec3>& pixels) {
    std::vector<uint8_t> raw;
    for (int y = 0; y < height; ++y) {
        raw.push_back(0);
        for (int x = 0; x < width; ++x) {
            const glm::u8vec3 p = pixels[size_t(y * width + x)];
            raw.insert(raw.end(), {p.x, p.y, p.z});
        }
    }
    uLongf packedSize = compressBound(uLong(raw.size()));
    std::vector<uint8_t> packed(packedSize);
    compress(packed.data(), &packedSize, raw.data(), uLong(raw.size()));
    packed.resize(packedSize);

    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    auto chunk = [&](const char* type, const std::vector<uint8_t>& data) {
        for (int b = 3; b >= 0; --b) png.push_back(uint8_t(data.size() >> (8 * b)));
        std::vector<uint8_t> body(type, type + 4);
        body.insert(body.end(), data.begin(), data.end());
        png.insert(png.end(), body.begin(), body.end());
        const uint32_t crc = uint32_t(crc32(0, body.data(), uInt(body.size())));
        for (int b = 3; b >= 0; --b) png.push_back(uint8_t(crc >> (8 * b)));
    };
    std::vector<uint8_t> header;
    for (uint32_t v : {uint32_t(width), uint32_t(height)})
        for (int b = 3; b >= 0; --b) header.push_back(uint8_t(v >> (8 * b)));
    header.insert(header.end(), {8, 2, 0, 0, 0});
    chunk("IHDR", header);
    chunk("IDAT", packed);
    chunk("IEND", {});
    return png;
}

bool hasWarning(const Scene& scene, const std::string& part) {
    for (const std::string& w : scene.warnings) {
        if (w.find(part) != std::string::npos) return true;
    }
    return false;
}

void writeFile(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

void writeFile(const std::filesystem::path& path, const std::string& text) {
    writeFile(path, std::vector<uint8_t>(text.begin(), text.end()));
}

}  // namespace pf::test
