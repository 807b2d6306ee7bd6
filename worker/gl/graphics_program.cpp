#include "gl/graphics_program.h"

#include <utility>

#include "gl/shader_stage.h"

namespace pf::gl {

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
    m_id = linkProgram({vs, fs}, {&vertex, &fragment}, pass);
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

void GraphicsProgram::set(const char* name, GLuint value) const { setUniform(m_id, name, value); }
void GraphicsProgram::set(const char* name, GLint value) const { setUniform(m_id, name, value); }
void GraphicsProgram::set(const char* name, float value) const { setUniform(m_id, name, value); }

}  // namespace pf::gl
