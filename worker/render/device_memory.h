// The device memory a render needs, known before it is spent: the scene (triangles,
// shading, vertices, BVH nodes, textures), the image buffers, SPPM's per-pixel
// statistics, the eye wavefront and the photon maps, each with the setting that
// shrinks it. Computed from counts, without GL, so the service can refuse a job at
// submission (422) that no worker could render, and the Renderer at load; compared
// with what the device reports (GL_NVX_gpu_memory_info, GL_ATI_meminfo) or the
// budget PHOTONFARM_DEVICE_MEMORY_MB configures.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/render_settings.h"

namespace pf {

// What the scene puts on the device. From a packed scene the counts are exact; from
// a triangle count alone (the server's scene record) vertices and nodes are estimated
// (sceneCountsFromTriangles says how).
struct SceneCounts {
    size_t triangles = 0;
    size_t vertices = 0;    // distinct (normal, uv) corners
    size_t bvhNodes = 0;
    size_t texels = 0;
    bool sppm = false;      // either photon map estimated by SPPM (render_plan.h)
    bool photons = true;    // the plan traces photons (false: no lights or photons 0)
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

// PHOTONFARM_DEVICE_MEMORY_MB when set, else the free memory the device reports
// (GL_NVX_gpu_memory_info, GL_ATI_meminfo), else 0. Needs a GL context; `source`
// says which.
size_t deviceMemoryBudget(std::string* source);

}  // namespace pf
