// The binary glTF container (.glb): a 12-byte header, a JSON chunk and an optional
// BIN chunk. Checked here, completely, before tinygltf sees the bytes: tinygltf 2.7.0
// bounds the BIN chunk without its 8-byte chunk header and can read past the end of
// a truncated file.
#pragma once

#include <cstdint>
#include <span>

namespace pf {

struct GlbChunks {
    std::span<const uint8_t> container;  // the bytes the header's length covers
    std::span<const uint8_t> json;
    std::span<const uint8_t> bin;  // empty when there is no BIN chunk
};

// True when bytes start with the glTF binary magic "glTF".
bool hasGlbMagic(std::span<const uint8_t> bytes);

// Splits a .glb into its chunks; SceneError when any length or type is inconsistent.
GlbChunks parseGlbContainer(std::span<const uint8_t> bytes);

}  // namespace pf
