// The device memory a render needs, known before it is spent: the scene (triangles,
// shading, vertices, BVH nodes, textures), the image buffers, SPPM's per-pixel
// statistics, the eye wavefront and the photon maps, each with the setting that
// shrinks it. Computed from counts, without GL, so the service can refuse a job at
// submission (422) that no worker could render, and the Renderer at load; compared
// with what the device reports (GL_NVX_gpu_memory_info, GL_ATI_meminfo) or the
// budget PHOTONFARM_DEVICE_MEMORY_MB configures (worker/render/device_memory.h; the
// server's --device-memory-mb). In api/ because the server plans with it too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/render_settings.h"

namespace pf {

// Device bytes of what the plan counts; worker/render/device_memory.h checks each
// against its GPU struct (shaders/shared/types.h).
namespace device_bytes {
constexpr size_t kTriangle = 48;         // GpuTriangle
constexpr size_t kTriangleShading = 16;  // GpuTriangleShading
constexpr size_t kVertex = 16;           // GpuVertex
constexpr size_t kBvhNode = 64;          // GpuWideBvhNode
constexpr size_t kTexel = 8;             // two packHalf2x16 words
constexpr size_t kSppmPixel = 32;        // GpuSppmPixel
constexpr size_t kPhoton = 48;           // GpuPhoton
constexpr size_t kLightVertex = 64;      // GpuLightVertex (camera connections)
constexpr size_t kCameraSplat = 24;      // CAMERA_SPLAT_WORDS uints a pixel
constexpr size_t kFirstHitPixel = 80;    // GpuFirstHitPixel (the render passes)
constexpr size_t kTriangleNode = 4;      // a triangle's glTF node (the objectIndex pass)
// Most photons one map's buffer stores (worker/photons/photon_tracer.cpp allocates
// within it; a device whose storage blocks are smaller caps it lower still).
constexpr uint32_t kMaxStoredPhotons = 1u << 24;
// An eye path's wavefront: two ray queues (GpuRay), a GpuHit, a GpuShadowRay, a
// GpuEstimateQuery and its radiance (vec4).
constexpr size_t kEyePath = 2 * 64 + 16 + 64 + 144 + 16;
constexpr size_t kMaxWavePaths = size_t(1) << 20;  // render/renderer.cpp's kMaxWave
}  // namespace device_bytes

// What the scene puts on the device. From a packed scene the counts are exact; from
// a triangle count alone (the server's scene record) vertices and nodes are estimated
// (sceneCountsFromTriangles says how).
struct SceneCounts {
    size_t triangles = 0;
    size_t vertices = 0;    // distinct (normal, uv) corners
    size_t bvhNodes = 0;
    size_t texels = 0;
    size_t environmentBytes = 0;  // the environment image's texels and distribution
    bool sppm = false;      // either photon map estimated by SPPM (render_plan.h)
    bool photons = true;    // the plan traces photons (false: no lights or photons 0)
    // Caustic photons connect to the camera (RenderPlan::cameraConnections; without the
    // plan, as from the server's scene record: wherever SPPM may estimate the caustics
    // and the setting allows, the larger answer).
    bool cameraConnections = false;
};
SceneCounts sceneCountsFromTriangles(size_t triangles, size_t texels, bool sppm, bool photons);

struct DeviceMemoryPart {
    std::string what;  // "the scene's triangles and BVH"
    size_t bytes = 0;
    std::string knob;  // what makes it smaller
};

struct DeviceMemoryPlan {
    std::vector<DeviceMemoryPart> parts;
    size_t total() const;
    nlohmann::json toJson() const;
};

DeviceMemoryPlan planDeviceMemory(const SceneCounts& counts, const RenderSettings& settings);

// Throws SettingsError when the plan exceeds `budgetBytes` (0: unknown, no check),
// naming the total, the budget, by how much, and the largest parts with their knobs.
void checkDeviceMemory(const DeviceMemoryPlan& plan, size_t budgetBytes, const std::string& budgetSource);

}  // namespace pf
