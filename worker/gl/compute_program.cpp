#include "gl/compute_program.h"

#include <utility>

#include "core/error.h"
#include "core/log.h"
#include "gl/gl_debug.h"

namespace pf::gl {
namespace {

std::string infoLog(GLuint object, bool isProgram) {
    GLint length = 0;
    if (isProgram) glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    else glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(length > 0 ? static_cast<size_t>(length) : 0, '\0');
    if (length > 0) {
        if (isProgram) glGetProgramInfoLog(object, length, nullptr, log.data());
        else glGetShaderInfoLog(object, length, nullptr, log.data());
    }
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

}  // namespace

ComputeProgram::ComputeProgram(std::string_view mainPath, const Defines& defines)
    : m_path(mainPath) {
    const AssembledSource source = assembleShader(mainPath, defines);
    const std::string pass = "ComputeProgram(shaders/" + m_path + ")";
    GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
    const char* text = source.text.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    const std::string log = source.rewriteLog(infoLog(shader, false));
    if (!ok) {
        glDeleteShader(shader);
        discardPendingErrors();  // the driver's own report of this failure
        throw GlError(pass, "compilation failed:\n" + log);
    }
    if (!log.empty() && log != "\n") log::debug(pass + ": compiler says:\n" + log);
    m_id = glCreateProgram();
    glAttachShader(m_id, shader);
    glLinkProgram(m_id);
    glDeleteShader(shader);
    glGetProgramiv(m_id, GL_LINK_STATUS, &ok);
    if (!ok) {
        const std::string linkLog = source.rewriteLog(infoLog(m_id, true));
        glDeleteProgram(m_id);
        m_id = 0;
        discardPendingErrors();
        throw GlError(pass, "link failed:\n" + linkLog);
    }
}

ComputeProgram::~ComputeProgram() {
    if (m_id) glDeleteProgram(m_id);
}

ComputeProgram::ComputeProgram(ComputeProgram&& other) noexcept
    : m_id(std::exchange(other.m_id, 0)), m_path(std::move(other.m_path)) {}

ComputeProgram& ComputeProgram::operator=(ComputeProgram&& other) noexcept {
    if (this != &other) {
        if (m_id) glDeleteProgram(m_id);
        m_id = std::exchange(other.m_id, 0);
        m_path = std::move(other.m_path);
    }
    return *this;
}

void ComputeProgram::set(const char* name, GLuint value) const {
    glProgramUniform1ui(m_id, glGetUniformLocation(m_id, name), value);
}
void ComputeProgram::set(const char* name, GLint value) const {
    glProgramUniform1i(m_id, glGetUniformLocation(m_id, name), value);
}
void ComputeProgram::set(const char* name, float value) const {
    glProgramUniform1f(m_id, glGetUniformLocation(m_id, name), value);
}

}  // namespace pf::gl
