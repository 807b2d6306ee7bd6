// The checkpoint wire format, shared by the worker (encode, decode on resume) and the
// server (checks before storing): little-endian
//   "PFCK"  u32 version (2)  u32 width  u32 height  u32 passes  f32 photonRadius
//   f32 evenSum[width*height*3]  f32 oddSum[width*height*3]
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
    uint32_t version = 2, width = 0, height = 0, passes = 0;
    float photonRadius = 0;
};

constexpr size_t kCheckpointHeaderBytes = 24;

inline size_t checkpointBytes(uint32_t width, uint32_t height) {
    return kCheckpointHeaderBytes + size_t(width) * height * 3 * sizeof(float) * 2;
}

// An empty string when bytes is a checkpoint of a width × height job with at most
// maxPasses passes; otherwise what is wrong.
inline std::string checkCheckpoint(std::string_view bytes, int width, int height, int maxPasses,
                                   CheckpointHeader* header) {
    if (bytes.size() < kCheckpointHeaderBytes || bytes.substr(0, 4) != "PFCK") return "not a photonfarm checkpoint";
    CheckpointHeader h;
    std::memcpy(&h.version, bytes.data() + 4, 4);
    std::memcpy(&h.width, bytes.data() + 8, 4);
    std::memcpy(&h.height, bytes.data() + 12, 4);
    std::memcpy(&h.passes, bytes.data() + 16, 4);
    std::memcpy(&h.photonRadius, bytes.data() + 20, 4);
    if (h.version != 2) return "checkpoint version " + std::to_string(h.version) + " is not supported";
    if (int64_t(h.width) != width || int64_t(h.height) != height)
        return "checkpoint is " + std::to_string(h.width) + "x" + std::to_string(h.height) + ", the job is " +
               std::to_string(width) + "x" + std::to_string(height);
    if (h.passes < 1 || int64_t(h.passes) > maxPasses) return "checkpoint passes out of range";
    if (!(h.photonRadius >= 0) || !std::isfinite(h.photonRadius)) return "checkpoint photon radius is not finite";
    if (bytes.size() != checkpointBytes(h.width, h.height))
        return "checkpoint has " + std::to_string(bytes.size()) + " bytes, expected " +
               std::to_string(checkpointBytes(h.width, h.height));
    if (header) *header = h;
    return {};
}

// The accumulation of a progressive render: the even and odd passes' sums, each
// width*height*3 floats.
struct CheckpointData {
    int width = 0, height = 0, passes = 0;
    float photonRadius = 0;
    std::vector<float> evenSum, oddSum;
};

inline std::string encodeCheckpoint(int width, int height, int passes, float photonRadius,
                                    std::span<const float> evenSum, std::span<const float> oddSum) {
    const CheckpointHeader h{2, uint32_t(width), uint32_t(height), uint32_t(passes), photonRadius};
    std::string out = "PFCK";
    out.reserve(checkpointBytes(h.width, h.height));
    out.append(reinterpret_cast<const char*>(&h.version), 4);
    out.append(reinterpret_cast<const char*>(&h.width), 4);
    out.append(reinterpret_cast<const char*>(&h.height), 4);
    out.append(reinterpret_cast<const char*>(&h.passes), 4);
    out.append(reinterpret_cast<const char*>(&h.photonRadius), 4);
    out.append(reinterpret_cast<const char*>(evenSum.data()), evenSum.size() * sizeof(float));
    out.append(reinterpret_cast<const char*>(oddSum.data()), oddSum.size() * sizeof(float));
    return out;
}

// Call only on bytes checkCheckpoint accepted.
inline CheckpointData decodeCheckpoint(std::string_view bytes) {
    CheckpointData c;
    CheckpointHeader h;
    std::memcpy(&h.width, bytes.data() + 8, 4);
    std::memcpy(&h.height, bytes.data() + 12, 4);
    std::memcpy(&h.passes, bytes.data() + 16, 4);
    std::memcpy(&h.photonRadius, bytes.data() + 20, 4);
    c.width = int(h.width);
    c.height = int(h.height);
    c.passes = int(h.passes);
    c.photonRadius = h.photonRadius;
    const size_t n = size_t(h.width) * h.height * 3;
    c.evenSum.resize(n);
    c.oddSum.resize(n);
    std::memcpy(c.evenSum.data(), bytes.data() + kCheckpointHeaderBytes, n * sizeof(float));
    std::memcpy(c.oddSum.data(), bytes.data() + kCheckpointHeaderBytes + n * sizeof(float), n * sizeof(float));
    return c;
}

}  // namespace pf::api
