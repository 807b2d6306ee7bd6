#include "render/device_memory.h"

#include <cstdlib>
#include <cstring>

#include "common/error.h"
#include "gl/gl.h"

namespace pf {

size_t deviceMemoryBudget(std::string* source) {
    if (const char* mb = std::getenv("PHOTONFARM_DEVICE_MEMORY_MB")) {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(mb, &end, 10);
        if (end == mb || *end != '\0' || v == 0)
            throw SettingsError(std::string("PHOTONFARM_DEVICE_MEMORY_MB=") + mb + ": expected a positive number of MiB");
        if (source) *source = "PHOTONFARM_DEVICE_MEMORY_MB allows";
        return size_t(v) << 20;
    }
    auto has = [](const char* name) {
        GLint n = 0;
        glGetIntegerv(GL_NUM_EXTENSIONS, &n);
        for (GLint i = 0; i < n; ++i)
            if (std::strcmp(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i))), name) == 0) return true;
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
    return 0;
}

}  // namespace pf
