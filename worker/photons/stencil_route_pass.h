// Draws shaders/photons/stencil_route.vert/.frag: every photon as one point over
// its cell's block of slots, routed by the stencil test to the cell's next free
// slot (stencil build, step 2; Purcell et al. 2003, §2.2.2). One draw call for all
// photons; GL orders per-fragment operations by primitive, so photon k of a cell
// (in input order) takes slot k and photons past the cell's slots are dropped.
#pragma once

#include <cstdint>

#include "gl/buffer.h"
#include "gl/graphics_program.h"
#include "photons/stencil_slots.h"

namespace pf {

class StencilRoutePass {
public:
    StencilRoutePass();

    void run(const gl::Buffer& photons, uint32_t count, const gl::Buffer& grid, StencilSlots& slots,
             const StencilLayout& layout);

private:
    gl::GraphicsProgram m_program;
};

}  // namespace pf
