#include "photons/grid_count_pass.h"

#include "common/check.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

GridCountPass::GridCountPass(bool withRanks)
    : m_withRanks(withRanks),
      m_program("photons/grid_count.comp",
                withRanks ? gl::Defines{{"GRID_COUNT_RANKS", "1"}} : gl::Defines{}) {}

void GridCountPass::run(const gl::Buffer& photons, uint32_t count, const gl::Buffer& grid,
                        gl::Buffer& cellCount, gl::Buffer* ranks) {
    PF_CHECK_EQ(ranks != nullptr, m_withRanks);
    cellCount.clear();
    photons.bindStorage(BINDING_PHOTONS);
    grid.bindStorage(BINDING_PHOTON_GRID);
    cellCount.bindStorage(BINDING_CELL_COUNT);
    if (ranks) ranks->bindStorage(BINDING_BUILD_SCRATCH0);
    m_program.set("u_count", count);
    gl::dispatch(m_withRanks ? "photons: grid count" : "photons: grid tally", m_program, count);
}

}  // namespace pf
