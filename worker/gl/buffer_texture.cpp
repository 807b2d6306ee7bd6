#include "gl/buffer_texture.h"

#include <utility>

namespace pf::gl {

BufferTexture::BufferTexture(const Buffer& buffer, GLenum format) {
    glCreateTextures(GL_TEXTURE_BUFFER, 1, &m_id);
    glTextureBuffer(m_id, format, buffer.id());
}

BufferTexture::~BufferTexture() {
    if (m_id) glDeleteTextures(1, &m_id);
}

BufferTexture::BufferTexture(BufferTexture&& other) noexcept : m_id(std::exchange(other.m_id, 0)) {}

BufferTexture& BufferTexture::operator=(BufferTexture&& other) noexcept {
    if (this != &other) {
        if (m_id) glDeleteTextures(1, &m_id);
        m_id = std::exchange(other.m_id, 0);
    }
    return *this;
}

void BufferTexture::bindUnit(GLuint unit) const { glBindTextureUnit(unit, m_id); }

size_t BufferTexture::maxTexels() {
    GLint n = 0;
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &n);
    return n > 0 ? size_t(n) : 65536;  // the GL minimum
}

}  // namespace pf::gl
