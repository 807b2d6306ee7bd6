// The checkpoint wire format, shared by the worker (encode, decode on resume) and the
// server (checks before storing): little-endian
//   "PFCK"  u32 version (3)  u32 width  u32 height  u32 passes  f32 photonRadius
//   u32 sppmLayers
//   f32 evenSum[width*height*3]  f32 oddSum[width*height*3]
//   f32 sppm[sppmLayers * 2 * width*height * 8]
// The last block is SPPM's per-pixel statistics (GpuSppmPixel, 8 floats each: caustic
// map then global map, each sppmLayers slot layers of width*height pixels), so that a
// resumed SPPM render keeps its per-pixel radii and flux instead of reseeding them;
// sppmLayers 0 leaves it out (other estimators, or a checkpoint that would be larger
// than kCheckpointSppmMaxBytes). Version 2 (no sppmLayers, no SPPM block; 24-byte
// header) is still read: such a resume reseeds the radii and stays consistent.
// Header-only and GL-free, so the server checks one without engine code; the worker's
// adaptor to the renderer's Checkpoint is worker/service/checkpoint_codec.h.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <span>
#include <string_view>
#include <vector>

namespace pf::api {

struct CheckpointHeader {
    uint32_t version = 3, width = 0, height = 0, passes = 0;
    float photonRadius = 0;
    uint32_t sppmLayers = 0;  // 0 in version 2
};

constexpr size_t kCheckpointHeaderBytesV2 = 24;
constexpr size_t kCheckpointHeaderBytes = 28;
constexpr uint32_t kSppmFloatsPerEntry = 8;  // sizeof(GpuSppmPixel) / 4
constexpr uint32_t kSppmMaps = 2;            // caustic, global
// Slot layers per pixel: the eye hit and up to 64 final-gather rays (RenderSettings).
constexpr uint32_t kMaxSppmLayers = 65;
// The worker leaves the SPPM block out of a checkpoint that would be larger than this,
// which stays under the server's default 64 MiB request limit (a 1024x1024 render with
// one slot layer carries it; larger ones resume with reseeded radii).
constexpr size_t kCheckpointSppmMaxBytes = size_t(48) << 20;

inline size_t sppmFloats(uint32_t width, uint32_t height, uint32_t sppmLayers) {
    return size_t(sppmLayers) * kSppmMaps * width * height * kSppmFloatsPerEntry;
}

inline size_t checkpointBytes(uint32_t width, uint32_t height, uint32_t sppmLayers = 0, uint32_t version = 3) {
    const size_t sums = size_t(width) * height * 3 * sizeof(float) * 2;
    if (version == 2) return kCheckpointHeaderBytesV2 + sums;
    return kCheckpointHeaderBytes + sums + sppmFloats(width, height, sppmLayers) * sizeof(float);
}

// The header fields as stored (bytes must hold at least the version-2 header; the
// version-3 field only when there are bytes for it).
inline CheckpointHeader readCheckpointHeader(std::string_view bytes) {
    CheckpointHeader h;
    std::memcpy(&h.version, bytes.data() + 4, 4);
    std::memcpy(&h.width, bytes.data() + 8, 4);
    std::memcpy(&h.height, bytes.data() + 12, 4);
    std::memcpy(&h.passes, bytes.data() + 16, 4);
    std::memcpy(&h.photonRadius, bytes.data() + 20, 4);
    if (h.version == 3 && bytes.size() >= kCheckpointHeaderBytes) std::memcpy(&h.sppmLayers, bytes.data() + 24, 4);
    return h;
}

// An empty string when bytes is a checkpoint of a width × height job with at most
// maxPasses passes; otherwise what is wrong.
inline std::string checkCheckpoint(std::string_view bytes, int width, int height, int maxPasses,
                                   CheckpointHeader* header) {
    if (bytes.size() < kCheckpointHeaderBytesV2 || bytes.substr(0, 4) != "PFCK") return "not a photonfarm checkpoint";
    const CheckpointHeader h = readCheckpointHeader(bytes);
    if (h.version != 2 && h.version != 3)
        return "checkpoint version " + std::to_string(h.version) + " is not supported (2 and 3 are)";
    if (h.version == 3) {
        if (bytes.size() < kCheckpointHeaderBytes) return "checkpoint header cut short";
        if (h.sppmLayers > kMaxSppmLayers)
            return "checkpoint has " + std::to_string(h.sppmLayers) + " SPPM slot layers, at most " +
                   std::to_string(kMaxSppmLayers) + " are possible";
    }
    if (int64_t(h.width) != width || int64_t(h.height) != height)
        return "checkpoint is " + std::to_string(h.width) + "x" + std::to_string(h.height) + ", the job is " +
               std::to_string(width) + "x" + std::to_string(height);
    if (h.passes < 1 || int64_t(h.passes) > maxPasses) return "checkpoint passes out of range";
    if (!(h.photonRadius >= 0) || !std::isfinite(h.photonRadius)) return "checkpoint photon radius is not finite";
    const size_t expected = checkpointBytes(h.width, h.height, h.sppmLayers, h.version);
    if (bytes.size() != expected)
        return "checkpoint has " + std::to_string(bytes.size()) + " bytes, expected " + std::to_string(expected);
    if (header) *header = h;
    return {};
}

// The accumulation of a progressive render: the even and odd passes' sums, each
// width*height*3 floats, and SPPM's statistics (sppmFloats(...) floats, or none).
struct CheckpointData {
    int width = 0, height = 0, passes = 0;
    float photonRadius = 0;
    uint32_t sppmLayers = 0;
    std::vector<float> evenSum, oddSum, sppm;
};

// Version 3. `sppm` is sppmFloats(width, height, sppmLayers) floats; when the
// checkpoint would be larger than kCheckpointSppmMaxBytes, or `sppm` does not hold
// whole slot layers, it is left out (sppmLayers 0).
inline std::string encodeCheckpoint(int width, int height, int passes, float photonRadius,
                                    std::span<const float> evenSum, std::span<const float> oddSum,
                                    std::span<const float> sppm = {}) {
    const size_t perLayer = sppmFloats(uint32_t(width), uint32_t(height), 1);
    uint32_t layers = perLayer > 0 && sppm.size() % perLayer == 0 ? uint32_t(sppm.size() / perLayer) : 0u;
    if (layers > kMaxSppmLayers ||
        checkpointBytes(uint32_t(width), uint32_t(height), layers) > kCheckpointSppmMaxBytes)
        layers = 0;
    const CheckpointHeader h{3, uint32_t(width), uint32_t(height), uint32_t(passes), photonRadius, layers};
    std::string out = "PFCK";
    out.reserve(checkpointBytes(h.width, h.height, layers));
    out.append(reinterpret_cast<const char*>(&h.version), 4);
    out.append(reinterpret_cast<const char*>(&h.width), 4);
    out.append(reinterpret_cast<const char*>(&h.height), 4);
    out.append(reinterpret_cast<const char*>(&h.passes), 4);
    out.append(reinterpret_cast<const char*>(&h.photonRadius), 4);
    out.append(reinterpret_cast<const char*>(&h.sppmLayers), 4);
    out.append(reinterpret_cast<const char*>(evenSum.data()), evenSum.size() * sizeof(float));
    out.append(reinterpret_cast<const char*>(oddSum.data()), oddSum.size() * sizeof(float));
    if (layers > 0) out.append(reinterpret_cast<const char*>(sppm.data()), sppm.size() * sizeof(float));
    return out;
}

// Call only on bytes checkCheckpoint accepted (version 2 or 3).
inline CheckpointData decodeCheckpoint(std::string_view bytes) {
    CheckpointData c;
    const CheckpointHeader h = readCheckpointHeader(bytes);
    c.width = int(h.width);
    c.height = int(h.height);
    c.passes = int(h.passes);
    c.photonRadius = h.photonRadius;
    c.sppmLayers = h.sppmLayers;
    const size_t n = size_t(h.width) * h.height * 3;
    const char* p = bytes.data() + (h.version == 2 ? kCheckpointHeaderBytesV2 : kCheckpointHeaderBytes);
    c.evenSum.resize(n);
    c.oddSum.resize(n);
    c.sppm.resize(sppmFloats(h.width, h.height, h.sppmLayers));
    std::memcpy(c.evenSum.data(), p, n * sizeof(float));
    std::memcpy(c.oddSum.data(), p + n * sizeof(float), n * sizeof(float));
    std::memcpy(c.sppm.data(), p + 2 * n * sizeof(float), c.sppm.size() * sizeof(float));
    return c;
}

}  // namespace pf::api
