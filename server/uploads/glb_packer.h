// A validated .gltf and its files repacked into one self-contained .glb, so workers
// keep downloading exactly one file per scene.
//
// Why not tinygltf's writer: Debian 12's tinygltf 2.7.0 writes images from their
// decoded pixels (WriteImageData): a JPEG is re-encoded by stb at quality 100, a
// 16-bit PNG is refused, every image becomes a base64 data: URI, and the JSON is
// rebuilt from its model (unknown members other than extensions/extras are dropped).
// So the repacking here works on the JSON itself and is lossless: every external buffer
// and image is appended byte for byte to the BIN chunk (4-byte aligned), buffers are
// renumbered (external ones become views into buffer 0, data: buffers stay as they
// are), images point at a new bufferView with their mimeType, and every other member,
// extensions included, is kept as written. A URI outside "buffers" and "images" (an
// extension's own file) is not something the engine reads, so it is left as written.
// The result is loaded again by the caller before it is stored, so a packing mistake
// can never reach a worker.
#pragma once

#include <functional>
#include <optional>
#include <string>

namespace pf::server {

// readUri returns the bytes of an external (non data:) URI as the loader resolved it,
// or nullopt (then ApiError 422 naming the URI).
std::string packGlb(const std::string& gltfJson,
                    const std::function<std::optional<std::string>(const std::string&)>& readUri);

}  // namespace pf::server
