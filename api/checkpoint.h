// The checkpoint wire format, shared by the worker (encode, decode on resume) and the
// server (checks before storing): little-endian
//   "PFCK"  u32 version (4)  u32 width  u32 height  u32 passes  f32 photonRadius
//   u32 sppmLayers  f32 photonWorkPerPhoton
//   f32 evenSum[width*height*3]  f32 oddSum[width*height*3]
//   f32 sppm[sppmLayers * 2 * width*height * 8]
// The last block is SPPM's per-pixel statistics (GpuSppmPixel, 8 floats each: caustic
// map then global map, each sppmLayers slot layers of width*height pixels), so that a
// resumed SPPM render keeps its per-pixel radii and flux instead of reseeding them;
// sppmLayers 0 leaves it out (other estimators, or a checkpoint that would be larger
// than kCheckpointSppmMaxBytes). Version 2 (no sppmLayers, no SPPM block; 24-byte
// header) is still read: such a resume reseeds the radii and stays consistent.
// photonWorkPerPhoton (version 4) is the eye-sample schedule's measure of the first
// pass (worker/render/eye_sample_schedule.h): a resume keeps each photon map for the
// eye samples the uninterrupted render would have. Version 3 (28-byte header, no such
// field) is still read: its resume gives every later map one eye sample.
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

// The version this code writes; it reads 2 to kCheckpointVersion.
constexpr uint32_t kCheckpointVersion = 4;

struct CheckpointHeader {
    uint32_t version = kCheckpointVersion, width = 0, height = 0, passes = 0;
    float photonRadius = 0;
    uint32_t sppmLayers = 0;        // 0 in version 2
    float photonWorkPerPhoton = 0;  // 0 before version 4
};

constexpr size_t kCheckpointHeaderBytesV2 = 24;
constexpr size_t kCheckpointHeaderBytesV3 = 28;
constexpr size_t kCheckpointHeaderBytes = 32;

inline size_t checkpointHeaderBytes(uint32_t version) {
    return version == 2 ? kCheckpointHeaderBytesV2 : version == 3 ? kCheckpointHeaderBytesV3 : kCheckpointHeaderBytes;
}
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

inline size_t checkpointBytes(uint32_t width, uint32_t height, uint32_t sppmLayers = 0,
                              uint32_t version = kCheckpointVersion) {
    const size_t sums = size_t(width) * height * 3 * sizeof(float) * 2;
    if (version == 2) return kCheckpointHeaderBytesV2 + sums;
    return checkpointHeaderBytes(version) + sums + sppmFloats(width, height, sppmLayers) * sizeof(float);
}

// The header fields as stored (bytes must hold at least the version-2 header; the
// later versions' fields only when there are bytes for them).
inline CheckpointHeader readCheckpointHeader(std::string_view bytes) {
    CheckpointHeader h;
    std::memcpy(&h.version, bytes.data() + 4, 4);
    std::memcpy(&h.width, bytes.data() + 8, 4);
    std::memcpy(&h.height, bytes.data() + 12, 4);
    std::memcpy(&h.passes, bytes.data() + 16, 4);
    std::memcpy(&h.photonRadius, bytes.data() + 20, 4);
    if (h.version >= 3 && bytes.size() >= kCheckpointHeaderBytesV3) std::memcpy(&h.sppmLayers, bytes.data() + 24, 4);
    if (h.version >= 4 && bytes.size() >= kCheckpointHeaderBytes)
        std::memcpy(&h.photonWorkPerPhoton, bytes.data() + 28, 4);
    return h;
}

// An empty string when bytes is a checkpoint of a width × height job with at most
// maxPasses passes; otherwise what is wrong.
inline std::string checkCheckpoint(std::string_view bytes, int width, int height, int maxPasses,
                                   CheckpointHeader* header) {
    if (bytes.size() < kCheckpointHeaderBytesV2 || bytes.substr(0, 4) != "PFCK") return "not a photonfarm checkpoint";
    const CheckpointHeader h = readCheckpointHeader(bytes);
    if (h.version < 2 || h.version > kCheckpointVersion)
        return "checkpoint version " + std::to_string(h.version) + " is not supported (2 to 4 are)";
    if (h.version >= 3) {
        if (bytes.size() < checkpointHeaderBytes(h.version)) return "checkpoint header cut short";
        if (h.sppmLayers > kMaxSppmLayers)
            return "checkpoint has " + std::to_string(h.sppmLayers) + " SPPM slot layers, at most " +
                   std::to_string(kMaxSppmLayers) + " are possible";
    }
    if (int64_t(h.width) != width || int64_t(h.height) != height)
        return "checkpoint is " + std::to_string(h.width) + "x" + std::to_string(h.height) + ", the job is " +
               std::to_string(width) + "x" + std::to_string(height);
    if (h.passes < 1 || int64_t(h.passes) > maxPasses) return "checkpoint passes out of range";
    if (!(h.photonRadius >= 0) || !std::isfinite(h.photonRadius)) return "checkpoint photon radius is not finite";
    if (!(h.photonWorkPerPhoton >= 0) || !std::isfinite(h.photonWorkPerPhoton))
        return "checkpoint photon work is not a finite number >= 0";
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
    float photonWorkPerPhoton = 0;
    uint32_t sppmLayers = 0;
    std::vector<float> evenSum, oddSum, sppm;
};

// Version 4. `sppm` is sppmFloats(width, height, sppmLayers) floats; when the
// checkpoint would be larger than kCheckpointSppmMaxBytes, or `sppm` does not hold
// whole slot layers, it is left out (sppmLayers 0).
inline std::string encodeCheckpoint(int width, int height, int passes, float photonRadius,
                                    std::span<const float> evenSum, std::span<const float> oddSum,
                                    std::span<const float> sppm = {}, float photonWorkPerPhoton = 0) {
    const size_t perLayer = sppmFloats(uint32_t(width), uint32_t(height), 1);
    uint32_t layers = perLayer > 0 && sppm.size() % perLayer == 0 ? uint32_t(sppm.size() / perLayer) : 0u;
    if (layers > kMaxSppmLayers ||
        checkpointBytes(uint32_t(width), uint32_t(height), layers) > kCheckpointSppmMaxBytes)
        layers = 0;
    const CheckpointHeader h{4, uint32_t(width), uint32_t(height), uint32_t(passes), photonRadius, layers,
                             photonWorkPerPhoton};
    std::string out = "PFCK";
    out.reserve(checkpointBytes(h.width, h.height, layers));
    out.append(reinterpret_cast<const char*>(&h.version), 4);
    out.append(reinterpret_cast<const char*>(&h.width), 4);
    out.append(reinterpret_cast<const char*>(&h.height), 4);
    out.append(reinterpret_cast<const char*>(&h.passes), 4);
    out.append(reinterpret_cast<const char*>(&h.photonRadius), 4);
    out.append(reinterpret_cast<const char*>(&h.sppmLayers), 4);
    out.append(reinterpret_cast<const char*>(&h.photonWorkPerPhoton), 4);
    out.append(reinterpret_cast<const char*>(evenSum.data()), evenSum.size() * sizeof(float));
    out.append(reinterpret_cast<const char*>(oddSum.data()), oddSum.size() * sizeof(float));
    if (layers > 0) out.append(reinterpret_cast<const char*>(sppm.data()), sppm.size() * sizeof(float));
    return out;
}

// Call only on bytes checkCheckpoint accepted (version 2 to 4).
inline CheckpointData decodeCheckpoint(std::string_view bytes) {
    CheckpointData c;
    const CheckpointHeader h = readCheckpointHeader(bytes);
    c.width = int(h.width);
    c.height = int(h.height);
    c.passes = int(h.passes);
    c.photonRadius = h.photonRadius;
    c.photonWorkPerPhoton = h.photonWorkPerPhoton;
    c.sppmLayers = h.sppmLayers;
    const size_t n = size_t(h.width) * h.height * 3;
    const char* p = bytes.data() + checkpointHeaderBytes(h.version);
    c.evenSum.resize(n);
    c.oddSum.resize(n);
    c.sppm.resize(sppmFloats(h.width, h.height, h.sppmLayers));
    std::memcpy(c.evenSum.data(), p, n * sizeof(float));
    std::memcpy(c.oddSum.data(), p + n * sizeof(float), n * sizeof(float));
    std::memcpy(c.sppm.data(), p + 2 * n * sizeof(float), c.sppm.size() * sizeof(float));
    return c;
}

}  // namespace pf::api
