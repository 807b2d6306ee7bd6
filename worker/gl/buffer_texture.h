// A buffer texture (GL_TEXTURE_BUFFER) over a Buffer's storage, move-only: what GLSL
// reads as a usamplerBuffer with texelFetch. Its size is limited in texels
// (GL_MAX_TEXTURE_BUFFER_SIZE), not by the storage-block limit, and it takes a
// texture unit instead of one of a shader's storage blocks.
#pragma once

#include <cstddef>

#include "gl/buffer.h"
#include "gl/gl.h"

namespace pf::gl {

class BufferTexture {
public:
    BufferTexture() = default;
    // RGBA32UI texels by default: the buffer's bytes in 16-byte groups (GL_R32UI:
    // one 32-bit word each).
    explicit BufferTexture(const Buffer& buffer, GLenum format = GL_RGBA32UI);
    ~BufferTexture();
    BufferTexture(BufferTexture&& other) noexcept;
    BufferTexture& operator=(BufferTexture&& other) noexcept;
    BufferTexture(const BufferTexture&) = delete;
    BufferTexture& operator=(const BufferTexture&) = delete;

    explicit operator bool() const { return m_id != 0; }
    GLuint id() const { return m_id; }
    void bindUnit(GLuint unit) const;

    // GL_MAX_TEXTURE_BUFFER_SIZE: the most texels one buffer texture may have.
    static size_t maxTexels();

private:
    GLuint m_id = 0;
};

}  // namespace pf::gl
