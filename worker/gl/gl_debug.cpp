#include "gl/gl_debug.h"

#include <sstream>

#include "common/error.h"
#include "common/log.h"
#include "gl/gl.h"

namespace pf::gl {
namespace {

thread_local std::string t_pendingError;

void GLAPIENTRY onDebugMessage(GLenum source, GLenum type, GLuint id, GLenum severity,
                               GLsizei length, const GLchar* message, const void*) {
    (void)source;
    (void)id;
    std::string text(message, length > 0 ? static_cast<size_t>(length) : std::string(message).size());
    if (type == GL_DEBUG_TYPE_ERROR) {
        if (t_pendingError.empty()) t_pendingError = text;
        return;
    }
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
    if (type == GL_DEBUG_TYPE_PUSH_GROUP || type == GL_DEBUG_TYPE_POP_GROUP) return;
    log::debug("GL: " + text);
}

const char* errorName(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        default: return "GL error";
    }
}

}  // namespace

void installDebugOutput(bool synchronous) {
    glEnable(GL_DEBUG_OUTPUT);
    if (synchronous) glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(onDebugMessage, nullptr);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
}

void throwPendingError(const std::string& pass) {
    std::string message;
    message.swap(t_pendingError);
    for (GLenum e; (e = glGetError()) != GL_NO_ERROR;) {
        if (message.empty()) message = errorName(e);
    }
    if (!message.empty()) throw GlError(pass, message);
}

void discardPendingErrors() {
    t_pendingError.clear();
    while (glGetError() != GL_NO_ERROR) {
    }
}

}  // namespace pf::gl
