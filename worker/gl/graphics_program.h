// A linked vertex + fragment program built from two assembled shaders
// (shader_library.h), the raster twin of ComputeProgram. Compile and link errors
// raise GlError naming both files, with the driver's log rewritten to file:line.
// The program owns an empty vertex array object: draws through it fetch no vertex
// attributes, so vertex shaders read their data from storage buffers by gl_VertexID.
#pragma once

#include <string>

#include "gl/gl.h"
#include "gl/shader_library.h"

namespace pf::gl {

class GraphicsProgram {
public:
    GraphicsProgram() = default;
    GraphicsProgram(std::string_view vertexPath, std::string_view fragmentPath,
                    const Defines& defines = {});
    ~GraphicsProgram();
    GraphicsProgram(GraphicsProgram&& other) noexcept;
    GraphicsProgram& operator=(GraphicsProgram&& other) noexcept;
    GraphicsProgram(const GraphicsProgram&) = delete;
    GraphicsProgram& operator=(const GraphicsProgram&) = delete;

    GLuint id() const { return m_id; }
    GLuint vertexArray() const { return m_vertexArray; }
    // "stencil_route.vert + stencil_route.frag", for messages.
    const std::string& name() const { return m_name; }
    explicit operator bool() const { return m_id != 0; }

    // Plain uniforms; unknown names are ignored (the compiler may have removed them).
    void set(const char* name, GLuint value) const;
    void set(const char* name, GLint value) const;
    void set(const char* name, float value) const;

private:
    void release();

    GLuint m_id = 0;
    GLuint m_vertexArray = 0;
    std::string m_name;
};

}  // namespace pf::gl
