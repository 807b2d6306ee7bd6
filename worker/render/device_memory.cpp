#include "render/device_memory.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string_view>

#include "common/error.h"
#include "gl/gl.h"

namespace pf {

namespace {

// /proc/meminfo's MemAvailable in bytes; 0 where it cannot be read.
size_t hostMemoryAvailable() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    size_t kib = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
        if (key == "MemAvailable:") return kib << 10;
    return 0;
}

// A software rasteriser keeps its buffers in host memory: its "device memory" is that.
bool isSoftwareRenderer() {
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    if (!renderer) return false;
    const std::string_view r(renderer);
    return r.find("llvmpipe") != r.npos || r.find("softpipe") != r.npos;
}

}  // namespace

SceneCounts sceneCountsOf(const PackedScene& packed, const RenderPlan& plan) {
    SceneCounts c;
    c.triangles = packed.triangles.size();
    c.vertices = packed.vertices.size();
    c.bvhNodes = packed.nodes.size();
    c.texels = packed.texels.size();
    c.environmentBytes = packed.lights.environmentMap.bytes();
    c.photons = plan.photons;
    c.sppm = plan.photons && (plan.causticEstimator == Estimator::kSppm || plan.globalEstimator == Estimator::kSppm);
    c.cameraConnections = plan.cameraConnections != kCameraConnectionsOff;
    return c;
}

size_t deviceMemoryBudget(std::string* source) {
    if (const char* mb = std::getenv("PHOTONFARM_DEVICE_MEMORY_MB")) {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(mb, &end, 10);
        if (end == mb || *end != '\0' || v == 0)
            throw SettingsError(std::string("PHOTONFARM_DEVICE_MEMORY_MB=") + mb +
                                ": expected a positive number of MiB");
        if (source) *source = "PHOTONFARM_DEVICE_MEMORY_MB allows";
        return size_t(v) << 20;
    }
    auto has = [](const char* name) {
        GLint n = 0;
        glGetIntegerv(GL_NUM_EXTENSIONS, &n);
        for (GLint i = 0; i < n; ++i)
            if (std::strcmp(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i))), name) == 0)
                return true;
        return false;
    };
    if (has("GL_NVX_gpu_memory_info")) {
        GLint kib = 0;
        glGetIntegerv(0x9049, &kib);  // GPU_MEMORY_INFO_CURRENT_AVAILABLE_VIDMEM_NVX
        if (source) *source = "free on the GPU (GL_NVX_gpu_memory_info)";
        return size_t(kib) << 10;
    }
    if (has("GL_ATI_meminfo")) {
        GLint kib[4] = {};
        glGetIntegerv(0x87FB, kib);  // VBO_FREE_MEMORY_ATI: [0] is the total free
        if (source) *source = "free on the GPU (GL_ATI_meminfo)";
        return size_t(kib[0]) << 10;
    }
    if (isSoftwareRenderer()) {
        if (source) *source = "available on the host, where the software renderer keeps its buffers (MemAvailable)";
        return hostMemoryAvailable();
    }
    return 0;
}

}  // namespace pf
