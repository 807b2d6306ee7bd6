#include "photons/stencil_init_pass.h"

#include <bit>

#include "gl/draw.h"

namespace pf {

StencilInitPass::StencilInitPass() : m_program("photons/stencil_init.vert", "photons/stencil_init.frag") {}

void StencilInitPass::run(StencilSlots& slots, const StencilLayout& layout) {
    const gl::Rect area{0, 0, layout.width, layout.height};
    slots.framebuffer().clearColorUint(StencilSlots::kIndex, glm::uvec4(0), area);
    slots.framebuffer().clearStencil(0, area);

    gl::DrawState state;
    state.viewport = area;
    state.colorWrites = false;
    state.stencil.enabled = true;
    state.stencil.func = GL_ALWAYS;
    state.stencil.ref = 0xff;
    state.stencil.onPass = GL_REPLACE;
    m_program.set("u_side", layout.side);
    // Values run to slots - 1; each of its bits is one draw.
    const int bits = std::bit_width(layout.slots - 1);
    for (int bit = 0; bit < bits; ++bit) {
        state.stencil.writeMask = 1u << bit;
        m_program.set("u_bit", GLuint(bit));
        gl::draw("photons: stencil init", m_program, slots.framebuffer(), state,
                 gl::Primitive::kTriangles, 3);
    }
}

}  // namespace pf
