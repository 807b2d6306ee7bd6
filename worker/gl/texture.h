// A 2-D texture with immutable storage (one mip level, nearest filtering), move-only.
// Render targets of the raster passes and the images compute passes read back with
// texelFetch.
#pragma once

#include "gl/gl.h"

namespace pf::gl {

class Texture {
public:
    Texture() = default;
    // internalFormat: a sized format (GL_RGBA32UI, GL_R32UI, GL_STENCIL_INDEX8, ...).
    Texture(GLenum internalFormat, int width, int height);
    ~Texture();
    Texture(Texture&& other) noexcept;
    Texture& operator=(Texture&& other) noexcept;
    Texture(const Texture&) = delete;
    Texture& operator=(const Texture&) = delete;

    GLuint id() const { return m_id; }
    GLenum format() const { return m_format; }
    int width() const { return m_width; }
    int height() const { return m_height; }
    explicit operator bool() const { return m_id != 0; }

    // Binds the texture to texture unit `unit` (a sampler's layout(binding = unit)).
    void bindUnit(GLuint unit) const;

    // The largest width or height a texture may have (GL_MAX_TEXTURE_SIZE).
    static int maxSize();

private:
    GLuint m_id = 0;
    GLenum m_format = 0;
    int m_width = 0;
    int m_height = 0;
};

}  // namespace pf::gl
