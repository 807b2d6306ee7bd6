// A framebuffer object over Textures (DSA), move-only. Colour attachments are
// numbered by draw buffer: attachColor(i, t) makes t the target of the fragment
// shader's `layout(location = i) out`.
#pragma once

#include <glm/glm.hpp>

#include "gl/gl.h"
#include "gl/texture.h"

namespace pf::gl {

// A pixel rectangle: viewports, scissored clears.
struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
};

class Framebuffer {
public:
    Framebuffer();
    ~Framebuffer();
    Framebuffer(Framebuffer&& other) noexcept;
    Framebuffer& operator=(Framebuffer&& other) noexcept;
    Framebuffer(const Framebuffer&) = delete;
    Framebuffer& operator=(const Framebuffer&) = delete;

    GLuint id() const { return m_id; }

    // Attachments refer to the textures, which must outlive their use here.
    void attachColor(int index, const Texture& texture);
    void attachStencil(const Texture& texture);
    // Routes locations 0..count-1 to colour attachments 0..count-1 and checks that
    // the framebuffer is complete; throws GlError naming `owner` otherwise.
    void finish(int colorCount, const char* owner);

    // Scissored clears of one integer colour attachment and of the stencil buffer.
    void clearColorUint(int index, const glm::uvec4& value, const Rect& rect);
    void clearStencil(int value, const Rect& rect);

    // The largest framebuffer a draw may cover: the smallest of GL_MAX_TEXTURE_SIZE,
    // GL_MAX_FRAMEBUFFER_WIDTH/HEIGHT and GL_MAX_VIEWPORT_DIMS.
    static int maxSize();

private:
    GLuint m_id = 0;
};

}  // namespace pf::gl
