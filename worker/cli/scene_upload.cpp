#include "cli/scene_upload.h"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace pf::cli {
namespace {

std::string readBytes(const std::filesystem::path& file, const std::string& what) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw SceneError("photonfarm submit: cannot read " + what + " (" + file.string() + ")");
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

int hexDigit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

}  // namespace

std::string percentDecoded(const std::string& uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && hexDigit(uri[i + 1]) >= 0 && hexDigit(uri[i + 2]) >= 0) {
            out += char(hexDigit(uri[i + 1]) * 16 + hexDigit(uri[i + 2]));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

SceneUpload sceneUploadFor(const std::filesystem::path& file) {
    SceneUpload upload;
    const std::string bytes = readBytes(file, "the scene");
    if (bytes.compare(0, 4, "glTF") == 0) {  // binary glTF, by its magic like the loader
        upload.glb = bytes;
        return upload;
    }
    const nlohmann::json gltf = nlohmann::json::parse(bytes, nullptr, false);
    if (!gltf.is_object()) throw SceneError("photonfarm submit: " + file.string() + " is neither a .glb nor glTF JSON");
    upload.parts.push_back({"file", bytes, file.filename().string(), "model/gltf+json"});
    std::set<std::string> sent;
    for (const char* list : {"buffers", "images"}) {
        if (!gltf.contains(list) || !gltf[list].is_array()) continue;
        for (const auto& entry : gltf[list]) {
            if (!entry.is_object() || !entry.contains("uri") || !entry["uri"].is_string()) continue;
            const std::string uri = entry["uri"];
            if (uri.rfind("data:", 0) == 0 || !sent.insert(uri).second) continue;  // embedded, or sent already
            const std::string path = percentDecoded(uri);
            upload.parts.push_back({"file", readBytes(file.parent_path() / path, "\"" + uri + "\""), path,
                                    "application/octet-stream"});
        }
    }
    return upload;
}

}  // namespace pf::cli
