#include "gl/framebuffer.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace pf::gl {
namespace {

// Clears honour the scissor box; this scopes it to one call.
template <typename F>
void scissored(const Rect& rect, F&& clear) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(rect.x, rect.y, rect.width, rect.height);
    clear();
    glDisable(GL_SCISSOR_TEST);
}

}  // namespace

Framebuffer::Framebuffer() { glCreateFramebuffers(1, &m_id); }

Framebuffer::~Framebuffer() {
    if (m_id) glDeleteFramebuffers(1, &m_id);
}

Framebuffer::Framebuffer(Framebuffer&& other) noexcept : m_id(std::exchange(other.m_id, 0)) {}

Framebuffer& Framebuffer::operator=(Framebuffer&& other) noexcept {
    if (this != &other) {
        if (m_id) glDeleteFramebuffers(1, &m_id);
        m_id = std::exchange(other.m_id, 0);
    }
    return *this;
}

void Framebuffer::attachColor(int index, const Texture& texture) {
    glNamedFramebufferTexture(m_id, GL_COLOR_ATTACHMENT0 + index, texture.id(), 0);
}

void Framebuffer::attachStencil(const Texture& texture) {
    glNamedFramebufferTexture(m_id, GL_STENCIL_ATTACHMENT, texture.id(), 0);
}

void Framebuffer::finish(int colorCount, const char* owner) {
    std::vector<GLenum> buffers;
    for (int i = 0; i < colorCount; ++i) buffers.push_back(GL_COLOR_ATTACHMENT0 + i);
    glNamedFramebufferDrawBuffers(m_id, colorCount, buffers.data());
    const GLenum status = glCheckNamedFramebufferStatus(m_id, GL_DRAW_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        char hex[16];
        std::snprintf(hex, sizeof hex, "0x%04x", status);
        throw GlError(owner, std::string("framebuffer incomplete (status ") + hex + ")");
    }
}

void Framebuffer::clearColorUint(int index, const glm::uvec4& value, const Rect& rect) {
    const GLuint v[4] = {value.x, value.y, value.z, value.w};
    glColorMaski(static_cast<GLuint>(index), GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    scissored(rect, [&] { glClearNamedFramebufferuiv(m_id, GL_COLOR, index, v); });
}

void Framebuffer::clearStencil(int value, const Rect& rect) {
    const GLint v = value;
    glStencilMask(0xff);  // stencil clears honour the write mask
    scissored(rect, [&] { glClearNamedFramebufferiv(m_id, GL_STENCIL, 0, &v); });
}

int Framebuffer::maxSize() {
    GLint width = 0, height = 0, viewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_FRAMEBUFFER_WIDTH, &width);
    glGetIntegerv(GL_MAX_FRAMEBUFFER_HEIGHT, &height);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    return std::min({Texture::maxSize(), int(width), int(height), int(viewport[0]), int(viewport[1])});
}

}  // namespace pf::gl
