#include "photons/stencil_route_pass.h"

#include "gl/draw.h"
#include "shared/bindings.h"

namespace pf {

StencilRoutePass::StencilRoutePass()
    : m_program("photons/stencil_route.vert", "photons/stencil_route.frag") {}

void StencilRoutePass::run(const gl::Buffer& photons, uint32_t count, const gl::Buffer& grid,
                           StencilSlots& slots, const StencilLayout& layout) {
    photons.bindStorage(BINDING_PHOTONS);
    grid.bindStorage(BINDING_PHOTON_GRID);
    m_program.set("u_side", layout.side);
    m_program.set("u_blocksPerRow", layout.blocksPerRow);
    m_program.set("u_width", float(layout.width));
    m_program.set("u_height", float(layout.height));

    gl::DrawState state;
    state.viewport = {0, 0, layout.width, layout.height};
    state.stencil.enabled = true;
    state.stencil.func = GL_EQUAL;
    state.stencil.ref = GLint(layout.slots - 1);
    state.stencil.onStencilFail = GL_INCR;
    state.stencil.onDepthFail = GL_INCR;
    state.stencil.onPass = GL_INCR;
    gl::draw("photons: stencil route", m_program, slots.framebuffer(), state, gl::Primitive::kPoints, count);
}

}  // namespace pf
