#include "gl/draw.h"

#include <string>

#include "common/check.h"
#include "gl/dispatch.h"
#include "gl/gl_debug.h"

namespace pf::gl {
namespace {

void applyStencil(const StencilState& s) {
    if (!s.enabled) return;
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(s.func, s.ref, s.readMask);
    glStencilMask(s.writeMask);
    glStencilOp(s.onStencilFail, s.onDepthFail, s.onPass);
}

// GL's defaults, so that a draw leaves no state behind for the next one.
void resetState() {
    glDisable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 0, 0xff);
    glStencilMask(0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDisable(GL_PROGRAM_POINT_SIZE);
    glBindVertexArray(0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
}

}  // namespace

void draw(std::string_view name, const GraphicsProgram& program, const Framebuffer& target,
          const DrawState& state, Primitive primitive, uint32_t vertices) {
    PF_CHECK(program);
    const std::string pass(name);
    glPushDebugGroup(GL_DEBUG_SOURCE_APPLICATION, 0, static_cast<GLsizei>(pass.size()), pass.data());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.id());
    glViewport(state.viewport.x, state.viewport.y, state.viewport.width, state.viewport.height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_PROGRAM_POINT_SIZE);
    applyStencil(state.stencil);
    const GLboolean color = state.colorWrites ? GL_TRUE : GL_FALSE;
    glColorMask(color, color, color, color);
    glUseProgram(program.id());
    glBindVertexArray(program.vertexArray());
    if (GpuProfiler* p = profiler()) p->begin(pass);
    if (vertices) glDrawArrays(static_cast<GLenum>(primitive), 0, static_cast<GLsizei>(vertices));
    if (GpuProfiler* p = profiler()) p->end();
    resetState();
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                    GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT |
                    GL_BUFFER_UPDATE_BARRIER_BIT);
    glPopDebugGroup();
    throwPendingError(pass);
}

float maxPointSize() {
    GLfloat range[2] = {1, 1};
    glGetFloatv(GL_POINT_SIZE_RANGE, range);
    return range[1];
}

}  // namespace pf::gl
