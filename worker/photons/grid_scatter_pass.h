// Binds and dispatches shaders/photons/grid_scatter.comp: each photon to
// cellStart[key] + rank (counting build, step 3).
#pragma once

#include <cstdint>

#include "gl/buffer.h"
#include "gl/compute_program.h"

namespace pf {

class GridScatterPass {
public:
    GridScatterPass();

    void run(const gl::Buffer& photons, uint32_t count, const gl::Buffer& grid,
             const gl::Buffer& cellStart, const gl::Buffer& ranks, gl::Buffer& gridPhotons);

private:
    gl::ComputeProgram m_program;
};

}  // namespace pf
