// A linked compute program built from an assembled shader (shader_library.h).
// Compile and link errors raise GlError naming the main file, with the driver's log
// rewritten to file:line.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "gl/gl.h"
#include "gl/shader_library.h"

namespace pf::gl {

class ComputeProgram {
public:
    ComputeProgram() = default;
    ComputeProgram(std::string_view mainPath, const Defines& defines = {});
    ~ComputeProgram();
    ComputeProgram(ComputeProgram&& other) noexcept;
    ComputeProgram& operator=(ComputeProgram&& other) noexcept;
    ComputeProgram(const ComputeProgram&) = delete;
    ComputeProgram& operator=(const ComputeProgram&) = delete;

    GLuint id() const { return m_id; }
    const std::string& path() const { return m_path; }
    explicit operator bool() const { return m_id != 0; }

    // Plain uniforms for small per-dispatch parameters; unknown names are ignored
    // (the compiler may have removed an unused uniform).
    void set(const char* name, GLuint value) const;
    void set(const char* name, GLint value) const;
    void set(const char* name, float value) const;
    void set(const char* name, const glm::vec4& value) const;

private:
    GLuint m_id = 0;
    std::string m_path;
};

}  // namespace pf::gl
