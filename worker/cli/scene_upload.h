// What `photonfarm submit` sends as a scene: a .glb as its bytes, a .gltf with the files
// it references (buffers and images by relative URI) as multipart/form-data, one part
// "file" per file named by its path relative to the .gltf's folder — the contract of
// POST /api/v1/scenes. The server validates, packs and refuses (URIs leaving the folder
// included); here a file that cannot be read is a SceneError naming the URI.
#pragma once

#include <filesystem>
#include <string>

#include <vector>

#include "api/client/server_client.h"

namespace pf::cli {

struct SceneUpload {
    std::string glb;                      // a .glb's bytes; empty for a .gltf
    std::vector<api::FilePart> parts;     // a .gltf and its files
};

SceneUpload sceneUploadFor(const std::filesystem::path& file);

// "my%20file.bin" → "my file.bin" (glTF URIs are percent-encoded).
std::string percentDecoded(const std::string& uri);

}  // namespace pf::cli
