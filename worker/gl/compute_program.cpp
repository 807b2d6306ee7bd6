#include "gl/compute_program.h"

#include <utility>

#include "gl/shader_stage.h"

namespace pf::gl {

ComputeProgram::ComputeProgram(std::string_view mainPath, const Defines& defines)
    : m_path(mainPath) {
    const AssembledSource source = assembleShader(mainPath, defines);
    const std::string pass = "ComputeProgram(shaders/" + m_path + ")";
    const GLuint shader = compileStage(GL_COMPUTE_SHADER, source, pass);
    m_id = linkProgram({shader}, {&source}, pass);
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

void ComputeProgram::set(const char* name, GLuint value) const { setUniform(m_id, name, value); }
void ComputeProgram::set(const char* name, GLint value) const { setUniform(m_id, name, value); }
void ComputeProgram::set(const char* name, float value) const { setUniform(m_id, name, value); }
void ComputeProgram::set(const char* name, const glm::vec4& value) const { setUniform(m_id, name, value); }

}  // namespace pf::gl
