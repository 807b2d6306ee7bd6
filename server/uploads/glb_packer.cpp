#include "uploads/glb_packer.h"

#include <algorithm>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "handlers/api_error.h"

namespace pf::server {
namespace {

bool isDataUri(const std::string& uri) { return uri.compare(0, 5, "data:") == 0; }

void pad(std::string& s, char with) {
    while (s.size() % 4) s += with;
}

void appendU32(std::string& out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out += char((v >> (8 * i)) & 0xff);
}

std::string mimeTypeOf(const std::string& uri, const std::string& bytes) {
    auto ends = [&](const char* ext) {
        std::string lower = uri;
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
        const std::string e = ext;
        return lower.size() >= e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0;
    };
    if (bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 || ends(".png")) return "image/png";
    if (bytes.compare(0, 3, "\xff\xd8\xff") == 0 || ends(".jpg") || ends(".jpeg")) return "image/jpeg";
    if (ends(".webp")) return "image/webp";
    if (ends(".ktx2")) return "image/ktx2";
    return "application/octet-stream";
}

}  // namespace

std::string packGlb(const std::string& gltfJson,
                    const std::function<std::optional<std::string>(const std::string&)>& readUri) {
    nlohmann::json gltf = nlohmann::json::parse(gltfJson);  // the loader already parsed it
    auto read = [&](const std::string& uri) {
        auto bytes = readUri(uri);
        if (!bytes)
            throw ApiError(422, ErrorCode::kInvalidScene, "the file of URI '" + uri + "' is not in the upload",
                           {{"uri", uri}});
        return std::move(*bytes);
    };
    std::string bin;
    // Buffers: external ones are appended to the BIN chunk (buffer 0); data: ones keep
    // their URI and are renumbered after it.
    std::vector<int> newIndex;
    std::vector<size_t> binOffset;
    nlohmann::json buffers = nlohmann::json::array({nlohmann::json::object()});
    if (gltf.contains("buffers"))
        for (auto& b : gltf["buffers"]) {
            const std::string uri = b.value("uri", "");
            if (!uri.empty() && !isDataUri(uri)) {
                newIndex.push_back(0);
                binOffset.push_back(bin.size());
                bin += read(uri);
                pad(bin, '\0');
            } else {
                newIndex.push_back(int(buffers.size()));
                binOffset.push_back(0);
                buffers.push_back(b);
            }
        }
    if (gltf.contains("bufferViews"))
        for (auto& v : gltf["bufferViews"]) {
            const int old = v.value("buffer", -1);
            if (old < 0 || old >= int(newIndex.size())) continue;  // the loader refused such files already
            v["buffer"] = newIndex[size_t(old)];
            if (newIndex[size_t(old)] == 0)
                v["byteOffset"] = v.value("byteOffset", uint64_t(0)) + binOffset[size_t(old)];
        }
    if (gltf.contains("images"))
        for (auto& image : gltf["images"]) {
            const std::string uri = image.value("uri", "");
            if (uri.empty() || isDataUri(uri)) continue;
            const std::string bytes = read(uri);
            if (!gltf.contains("bufferViews")) gltf["bufferViews"] = nlohmann::json::array();
            gltf["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}});
            image.erase("uri");
            image["bufferView"] = gltf["bufferViews"].size() - 1;
            if (!image.contains("mimeType")) image["mimeType"] = mimeTypeOf(uri, bytes);
            bin += bytes;
            pad(bin, '\0');
        }
    if (bin.empty()) buffers.erase(0);  // nothing external: no BIN chunk
    else buffers[0]["byteLength"] = bin.size();
    if (buffers.empty()) gltf.erase("buffers");
    else gltf["buffers"] = buffers;
    if (bin.empty() && gltf.contains("bufferViews"))
        for (auto& v : gltf["bufferViews"]) v["buffer"] = v.value("buffer", 1) - 1;

    std::string json = gltf.dump();
    pad(json, ' ');
    std::string glb = "glTF";
    appendU32(glb, 2);
    appendU32(glb, uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
    appendU32(glb, uint32_t(json.size()));
    glb += "JSON";
    glb += json;
    if (!bin.empty()) {
        appendU32(glb, uint32_t(bin.size()));
        glb += std::string("BIN\0", 4);
        glb += bin;
    }
    return glb;
}

}  // namespace pf::server
