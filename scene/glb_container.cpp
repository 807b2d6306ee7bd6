#include "scene/glb_container.h"

#include <cstring>
#include <limits>
#include <string>

#include "common/error.h"

namespace pf {
namespace {

constexpr uint32_t kGlbVersion = 2;
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON" little-endian
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr size_t kHeaderBytes = 12;
constexpr size_t kChunkHeaderBytes = 8;

uint32_t readU32(std::span<const uint8_t> bytes, size_t offset) {
    const uint8_t* p = bytes.data() + offset;
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 |
           uint32_t(p[3]) << 24;
}

[[noreturn]] void fail(const std::string& why) {
    throw SceneError("GltfLoader::parseGlbContainer(): invalid .glb: " + why);
}

}  // namespace

bool hasGlbMagic(std::span<const uint8_t> bytes) {
    return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

GlbChunks parseGlbContainer(std::span<const uint8_t> bytes) {
    if (!hasGlbMagic(bytes)) fail("no \"glTF\" magic");
    if (bytes.size() < kHeaderBytes + kChunkHeaderBytes)
        fail("truncated: " + std::to_string(bytes.size()) +
             " bytes, too short for a header");
    const uint32_t version = readU32(bytes, 4);
    if (version != kGlbVersion)
        fail("container version " + std::to_string(version) + ", only 2 is supported");
    const uint64_t length = readU32(bytes, 8);
    if (length > bytes.size()) {
        fail("truncated: the header says " + std::to_string(length) +
             " bytes, the file has " + std::to_string(bytes.size()));
    }
    if (length < kHeaderBytes + kChunkHeaderBytes)
        fail("the header's length " + std::to_string(length) + " is too short");

    GlbChunks chunks;
    chunks.container = bytes.first(length);
    const uint64_t jsonLength = readU32(bytes, 12);
    if (readU32(bytes, 16) != kChunkJson) fail("the first chunk is not JSON");
    const uint64_t jsonEnd = kHeaderBytes + kChunkHeaderBytes + jsonLength;
    if (jsonLength == 0 || jsonEnd > length) {
        fail("JSON chunk of " + std::to_string(jsonLength) + " bytes does not fit in " +
             std::to_string(length) + " bytes");
    }
    chunks.json = bytes.subspan(kHeaderBytes + kChunkHeaderBytes, jsonLength);
    if (jsonEnd == length) return chunks;

    // tinygltf insists on a BIN chunk right after the JSON whenever bytes remain.
    if (jsonEnd + kChunkHeaderBytes > length)
        fail("truncated chunk header after the JSON");
    const uint64_t binLength = readU32(bytes, jsonEnd);
    if (readU32(bytes, jsonEnd + 4) != kChunkBin) fail("the second chunk is not BIN");
    if (binLength < 4 || binLength % 4 != 0)
        fail("BIN chunk length " + std::to_string(binLength) +
             " is not a positive multiple of 4");
    if (jsonEnd + kChunkHeaderBytes + binLength > length) {
        fail("BIN chunk of " + std::to_string(binLength) + " bytes does not fit in " +
             std::to_string(length) + " bytes");
    }
    chunks.bin = bytes.subspan(jsonEnd + kChunkHeaderBytes, binLength);
    return chunks;
}

}  // namespace pf
