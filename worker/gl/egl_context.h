// A headless OpenGL 4.5 core context through EGL, with no window system.
//
// Device choice: EGL_EXT_platform_device lists the devices; a hardware device is
// preferred over software (EGL_MESA_device_software marks llvmpipe), and
// `Options::device` picks one by index. When no device platform exists the
// surfaceless platform (EGL_MESA_platform_surfaceless) is tried. The context is made
// current on the calling thread with no surface (EGL_KHR_surfaceless_context).
// Failures raise ContextError naming the missing extension or the failing call.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace pf::gl {

struct DeviceInfo {
    int index = -1;           // EGL device index, -1 on the surfaceless platform
    std::string platform;     // "device" or "surfaceless"
    std::string eglExtensions;
    bool software = false;    // llvmpipe or another CPU rasteriser
    std::string vendor;       // GL_VENDOR
    std::string renderer;     // GL_RENDERER
    std::string version;      // GL_VERSION
    std::string describe() const;
};

class EglContext {
public:
    struct Options {
        int device = -1;          // EGL device index; -1 chooses (hardware first)
        bool validation = false;  // synchronous KHR_debug output, debug context
        bool requireHardware = false;  // refuse software renderers
    };

    // Creates the context and makes it current on this thread.
    static std::unique_ptr<EglContext> create(const Options& options);
    // Options from the environment: PHOTONFARM_EGL_DEVICE, PHOTONFARM_GPU_VALIDATION.
    static Options optionsFromEnvironment();

    ~EglContext();
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    const DeviceInfo& info() const { return m_info; }
    void makeCurrent();

private:
    EglContext() = default;
    void* m_display = nullptr;
    void* m_context = nullptr;
    DeviceInfo m_info;
};

}  // namespace pf::gl
