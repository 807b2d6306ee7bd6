#include "gl/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <sstream>

#include "common/error.h"
#include "common/log.h"
#include "gl/gl.h"
#include "gl/gl_debug.h"

namespace pf::gl {
namespace {

std::string eglErrorText(EGLint e) {
    switch (e) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
        case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
        default: {
            std::ostringstream s;
            s << "EGL error 0x" << std::hex << e;
            return s.str();
        }
    }
}

[[noreturn]] void fail(const std::string& what) {
    throw ContextError("EglContext::create(): " + what);
}

[[noreturn]] void failCall(const char* call) {
    fail(std::string(call) + " failed: " + eglErrorText(eglGetError()));
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

template <typename F>
F proc(const char* name) {
    return reinterpret_cast<F>(eglGetProcAddress(name));
}

struct Candidate {
    int index;
    EGLDeviceEXT device;
    std::string extensions;
    bool software;
};

std::vector<Candidate> listDevices() {
    std::vector<Candidate> result;
    const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(clientExt, "EGL_EXT_device_enumeration") &&
        !hasExtension(clientExt, "EGL_EXT_device_base"))
        return result;
    auto queryDevices = proc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto queryString = proc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    if (!queryDevices || !queryString) return result;
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (!queryDevices(16, devices, &count)) return result;
    for (EGLint i = 0; i < count; ++i) {
        const char* ext = queryString(devices[i], EGL_EXTENSIONS);
        result.push_back({i, devices[i], ext ? ext : "",
                          hasExtension(ext, "EGL_MESA_device_software")});
    }
    return result;
}

EGLDisplay openDisplay(const EglContext::Options& options, DeviceInfo& info) {
    const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay = proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    if (!getPlatformDisplay) fail("eglGetPlatformDisplayEXT is missing (EGL_EXT_platform_base)");

    if (hasExtension(clientExt, "EGL_EXT_platform_device")) {
        std::vector<Candidate> devices = listDevices();
        std::ostringstream found;
        for (const auto& d : devices)
            found << (found.tellp() ? ", " : "") << d.index << (d.software ? " (software)" : " (hardware)");
        log::info("EglContext: found " + std::to_string(devices.size()) + " EGL device(s)" +
                  (devices.empty() ? "" : ": " + found.str()));
        const Candidate* chosen = nullptr;
        if (options.device >= 0) {
            if (options.device >= static_cast<int>(devices.size()))
                fail("EGL device " + std::to_string(options.device) + " requested, " +
                     std::to_string(devices.size()) + " found");
            chosen = &devices[options.device];
        } else {
            for (const auto& d : devices)
                if (!d.software) { chosen = &d; break; }
            if (!chosen && !devices.empty()) chosen = &devices[0];
        }
        if (chosen) {
            EGLDisplay display = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, chosen->device, nullptr);
            if (display != EGL_NO_DISPLAY) {
                info.index = chosen->index;
                info.platform = "device";
                info.eglExtensions = chosen->extensions;
                return display;
            }
            log::warn("EglContext: eglGetPlatformDisplayEXT(device " +
                      std::to_string(chosen->index) + ") failed: " + eglErrorText(eglGetError()));
        }
    }
    if (hasExtension(clientExt, "EGL_MESA_platform_surfaceless")) {
        EGLDisplay display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display != EGL_NO_DISPLAY) {
            info.platform = "surfaceless";
            return display;
        }
    }
    fail("no EGL device: neither EGL_EXT_platform_device nor EGL_MESA_platform_surfaceless "
         "gave a display (install libegl-mesa0 and libgl1-mesa-dri, or the NVIDIA EGL driver)");
}

}  // namespace

std::string DeviceInfo::describe() const {
    std::ostringstream s;
    s << renderer << " (" << vendor << ", OpenGL " << version << ", "
      << (software ? "software" : "hardware") << ", EGL " << platform;
    if (index >= 0) s << " " << index;
    s << ")";
    return s.str();
}

EglContext::Options EglContext::optionsFromEnvironment() {
    Options o;
    if (const char* d = std::getenv("PHOTONFARM_EGL_DEVICE")) o.device = std::atoi(d);
    if (const char* v = std::getenv("PHOTONFARM_GPU_VALIDATION")) o.validation = std::atoi(v) != 0;
    return o;
}

std::unique_ptr<EglContext> EglContext::create(const Options& options) {
    std::unique_ptr<EglContext> ctx(new EglContext);
    EGLDisplay display = openDisplay(options, ctx->m_info);
    if (options.requireHardware && ctx->m_info.platform == "device" &&
        hasExtension(ctx->m_info.eglExtensions.c_str(), "EGL_MESA_device_software"))
        fail("a hardware GPU is required but the only EGL device found is Mesa's software "
             "renderer (is the NVIDIA EGL vendor library installed and the GPU visible?)");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) failCall("eglInitialize");
    ctx->m_display = display;

    const char* displayExt = eglQueryString(display, EGL_EXTENSIONS);
    if (!hasExtension(displayExt, "EGL_KHR_surfaceless_context"))
        fail("EGL_KHR_surfaceless_context is missing: cannot render without a surface");
    if (!eglBindAPI(EGL_OPENGL_API)) failCall("eglBindAPI(EGL_OPENGL_API)");

    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(displayExt, "EGL_KHR_no_config_context") &&
        !hasExtension(displayExt, "EGL_MESA_configless_context")) {
        const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLint n = 0;
        if (!eglChooseConfig(display, want, &config, 1, &n) || n == 0)
            failCall("eglChooseConfig(EGL_OPENGL_BIT)");
    }
    const EGLint attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
        EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
        EGL_CONTEXT_OPENGL_DEBUG, options.validation ? EGL_TRUE : EGL_FALSE, EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs);
    if (context == EGL_NO_CONTEXT)
        fail("eglCreateContext(OpenGL 4.5 core) failed: " + eglErrorText(eglGetError()) +
             " (the device does not offer OpenGL 4.5 core)");
    ctx->m_context = context;
    ctx->makeCurrent();

    DeviceInfo& info = ctx->m_info;
    auto str = [](GLenum e) {
        const GLubyte* s = glGetString(e);
        return std::string(s ? reinterpret_cast<const char*>(s) : "?");
    };
    info.vendor = str(GL_VENDOR);
    info.renderer = str(GL_RENDERER);
    info.version = str(GL_VERSION);
    info.software = info.software || hasExtension(info.eglExtensions.c_str(), "EGL_MESA_device_software") ||
                    info.renderer.find("llvmpipe") != std::string::npos ||
                    info.renderer.find("softpipe") != std::string::npos;
    GLint glMajor = 0, glMinor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &glMajor);
    glGetIntegerv(GL_MINOR_VERSION, &glMinor);
    if (glMajor * 10 + glMinor < 45)
        fail("OpenGL 4.5 core needed, device gives " + info.version);
    log::info("EglContext: " + info.describe());
    if (options.requireHardware && info.software)
        fail("a hardware GPU is required but EGL chose the software renderer '" + info.renderer +
             "' (is the NVIDIA EGL vendor library installed and the GPU visible?)");
    installDebugOutput(options.validation);
    return ctx;
}

void EglContext::makeCurrent() {
    if (!eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, m_context))
        failCall("eglMakeCurrent");
}

EglContext::~EglContext() {
    if (m_display) {
        eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (m_context) eglDestroyContext(m_display, m_context);
        // No eglTerminate: EGL gives every context on a device the same display, and
        // terminating it would break the others; the process exit releases it.
    }
}

}  // namespace pf::gl
