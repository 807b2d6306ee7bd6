// Checks on a glTF's JSON made before tinygltf parses it, for what tinygltf 2.7.0
// does not guard itself:
//   - nesting depth: its extras/extensions converter recurses once per level, so a
//     deeply nested "extras" would overflow the stack;
//   - URIs of buffers and images, against the FileAccessPolicy (so the error names
//     the URI, before any file is touched);
//   - the byte range of images stored in a bufferView, which tinygltf hands to the
//     image decoder without checking it against the buffer.
// Syntax errors surface here first, as "malformed JSON".
#pragma once

#include <cstdint>
#include <span>

namespace pf {

class FileAccessPolicy;

constexpr int kMaxJsonDepth = 64;

void preflightGltfJson(std::span<const uint8_t> json, const FileAccessPolicy& policy);

}  // namespace pf
