// Draws shaders/photons/stencil_init.vert/.frag: clears the slot framebuffer's
// index plane and stencil over the layout, then writes each slot's stencil value
// (slots - 1 - slot) one bit plane per draw (stencil build, step 1).
#pragma once

#include "gl/graphics_program.h"
#include "photons/stencil_slots.h"

namespace pf {

class StencilInitPass {
public:
    StencilInitPass();

    void run(StencilSlots& slots, const StencilLayout& layout);

private:
    gl::GraphicsProgram m_program;
};

}  // namespace pf
