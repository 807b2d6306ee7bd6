// Binds and dispatches shaders/photons/grid_count.comp: photons per cell, and
// optionally each photon's rank within its cell (counting build, step 1).
#pragma once

#include <cstdint>

#include "gl/buffer.h"
#include "gl/compute_program.h"

namespace pf {

class GridCountPass {
public:
    // withRanks = false builds the variant that only counts (the stencil tally).
    explicit GridCountPass(bool withRanks);

    // Zeroes `cellCount`, then counts the first `count` photons into it; `ranks`
    // (uint per photon) must be given exactly when the pass was made withRanks.
    void run(const gl::Buffer& photons, uint32_t count, const gl::Buffer& grid, gl::Buffer& cellCount,
             gl::Buffer* ranks);

private:
    bool m_withRanks;
    gl::ComputeProgram m_program;
};

}  // namespace pf
