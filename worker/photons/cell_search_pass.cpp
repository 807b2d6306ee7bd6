#include "photons/cell_search_pass.h"

#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

CellSearchPass::CellSearchPass() : m_program("photons/cell_search.comp") {}

void CellSearchPass::run(const gl::Buffer& pairs, uint32_t count, uint32_t cells,
                         gl::Buffer& cellStart, gl::Buffer& cellCount) {
    pairs.bindStorage(BINDING_BUILD_SCRATCH0);
    cellStart.bindStorage(BINDING_CELL_START);
    cellCount.bindStorage(BINDING_CELL_COUNT);
    m_program.set("u_count", count);
    m_program.set("u_cells", cells);
    gl::dispatch("photons: cell search", m_program, cells);
}

}  // namespace pf
