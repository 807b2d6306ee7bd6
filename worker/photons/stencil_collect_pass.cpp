#include "photons/stencil_collect_pass.h"

#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

StencilCollectPass::StencilCollectPass()
    : m_program("photons/stencil_collect.comp") {}

void StencilCollectPass::run(const StencilSlots& slots, const StencilLayout& layout, PhotonMap& out) {
    slots.bindPlanes();
    out.cellTotal.bindStorage(BINDING_BUILD_SCRATCH0);
    out.grid.bindStorage(BINDING_PHOTON_GRID);
    out.cellStart.bindStorage(BINDING_CELL_START);
    out.cellCount.bindStorage(BINDING_CELL_COUNT);
    out.photons.bindStorage(BINDING_GRID_PHOTONS);
    m_program.set("u_cells", layout.cells);
    m_program.set("u_side", layout.side);
    m_program.set("u_blocksPerRow", layout.blocksPerRow);
    gl::dispatch("photons: stencil collect", m_program, uint64_t(layout.cells) * layout.slots);
}

}  // namespace pf
