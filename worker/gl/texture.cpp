#include "gl/texture.h"

#include <utility>

#include "common/check.h"

namespace pf::gl {

Texture::Texture(GLenum internalFormat, int width, int height)
    : m_format(internalFormat), m_width(width), m_height(height) {
    PF_CHECK(width > 0 && height > 0);
    glCreateTextures(GL_TEXTURE_2D, 1, &m_id);
    glTextureStorage2D(m_id, 1, internalFormat, width, height);
    glTextureParameteri(m_id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(m_id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTextureParameteri(m_id, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(m_id, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

Texture::~Texture() {
    if (m_id) glDeleteTextures(1, &m_id);
}

Texture::Texture(Texture&& other) noexcept
    : m_id(std::exchange(other.m_id, 0)),
      m_format(other.m_format),
      m_width(other.m_width),
      m_height(other.m_height) {}

Texture& Texture::operator=(Texture&& other) noexcept {
    if (this != &other) {
        if (m_id) glDeleteTextures(1, &m_id);
        m_id = std::exchange(other.m_id, 0);
        m_format = other.m_format;
        m_width = other.m_width;
        m_height = other.m_height;
    }
    return *this;
}

void Texture::bindUnit(GLuint unit) const { glBindTextureUnit(unit, m_id); }

int Texture::maxSize() {
    GLint size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &size);
    return size;
}

}  // namespace pf::gl
