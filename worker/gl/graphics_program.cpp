#include "gl/graphics_program.h"

#include <utility>

#include "core/error.h"
#include "core/log.h"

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

// Compiles one stage; on failure throws with the log mapped back to source files.
GLuint compileStage(GLenum stage, const AssembledSource& source, const std::string& pass) {
    GLuint shader = glCreateShader(stage);
    const char* text = source.text.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    const std::string log = source.rewriteLog(infoLog(shader, false));
    if (!ok) {
        glDeleteShader(shader);
        throw GlError(pass, "compilation of shaders/" + source.files.at(1) + " failed:\n" + log);
    }
    if (!log.empty() && log != "\n") log::debug(pass + ": compiler says:\n" + log);
    return shader;
}

}  // namespace

GraphicsProgram::GraphicsProgram(std::string_view vertexPath, std::string_view fragmentPath,
                                 const Defines& defines)
    : m_name(std::string(vertexPath) + " + " + std::string(fragmentPath)) {
    const std::string pass = "GraphicsProgram(shaders/" + m_name + ")";
    const AssembledSource vertex = assembleShader(vertexPath, defines);
    const AssembledSource fragment = assembleShader(fragmentPath, defines);
    const GLuint vs = compileStage(GL_VERTEX_SHADER, vertex, pass);
    GLuint fs = 0;
    try {
        fs = compileStage(GL_FRAGMENT_SHADER, fragment, pass);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    m_id = glCreateProgram();
    glAttachShader(m_id, vs);
    glAttachShader(m_id, fs);
    glLinkProgram(m_id);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(m_id, GL_LINK_STATUS, &ok);
    if (!ok) {
        // Link errors name no source string reliably; both rewrites are tried.
        const std::string linkLog = fragment.rewriteLog(vertex.rewriteLog(infoLog(m_id, true)));
        glDeleteProgram(m_id);
        m_id = 0;
        throw GlError(pass, "link failed:\n" + linkLog);
    }
    glCreateVertexArrays(1, &m_vertexArray);
}

GraphicsProgram::~GraphicsProgram() { release(); }

void GraphicsProgram::release() {
    if (m_vertexArray) glDeleteVertexArrays(1, &m_vertexArray);
    if (m_id) glDeleteProgram(m_id);
    m_vertexArray = 0;
    m_id = 0;
}

GraphicsProgram::GraphicsProgram(GraphicsProgram&& other) noexcept
    : m_id(std::exchange(other.m_id, 0)),
      m_vertexArray(std::exchange(other.m_vertexArray, 0)),
      m_name(std::move(other.m_name)) {}

GraphicsProgram& GraphicsProgram::operator=(GraphicsProgram&& other) noexcept {
    if (this != &other) {
        release();
        m_id = std::exchange(other.m_id, 0);
        m_vertexArray = std::exchange(other.m_vertexArray, 0);
        m_name = std::move(other.m_name);
    }
    return *this;
}

void GraphicsProgram::set(const char* name, GLuint value) const {
    glProgramUniform1ui(m_id, glGetUniformLocation(m_id, name), value);
}
void GraphicsProgram::set(const char* name, GLint value) const {
    glProgramUniform1i(m_id, glGetUniformLocation(m_id, name), value);
}
void GraphicsProgram::set(const char* name, float value) const {
    glProgramUniform1f(m_id, glGetUniformLocation(m_id, name), value);
}

}  // namespace pf::gl
