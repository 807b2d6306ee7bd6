// Binds and dispatches shaders/photons/cell_search.comp: per cell, a binary search
// of the sorted pairs for its first photon and its count (Purcell et al. 2003, §2.2.1).
#pragma once

#include <cstdint>

#include "gl/buffer.h"
#include "gl/compute_program.h"

namespace pf {

class CellSearchPass {
public:
    CellSearchPass();

    // pairs: sorted (key, index), the first `count` real. Writes `cells` entries of
    // cellStart and cellCount.
    void run(const gl::Buffer& pairs, uint32_t count, uint32_t cells, gl::Buffer& cellStart,
             gl::Buffer& cellCount);

private:
    gl::ComputeProgram m_program;
};

}  // namespace pf
