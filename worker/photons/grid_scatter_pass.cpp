#include "photons/grid_scatter_pass.h"

#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

GridScatterPass::GridScatterPass() : m_program("photons/grid_scatter.comp") {}

void GridScatterPass::run(const gl::Buffer& photons, uint32_t count, const gl::Buffer& grid,
                          const gl::Buffer& cellStart, const gl::Buffer& ranks,
                          gl::Buffer& gridPhotons) {
    photons.bindStorage(BINDING_PHOTONS);
    grid.bindStorage(BINDING_PHOTON_GRID);
    cellStart.bindStorage(BINDING_CELL_START);
    ranks.bindStorage(BINDING_BUILD_SCRATCH0);
    gridPhotons.bindStorage(BINDING_GRID_PHOTONS);
    m_program.set("u_count", count);
    gl::dispatch("photons: grid scatter", m_program, count);
}

}  // namespace pf
