// Binds and dispatches shaders/photons/bitonic_gather.comp: the photons in the
// order of the sorted (key, index) pairs.
#pragma once

#include <cstdint>

#include "gl/buffer.h"
#include "gl/compute_program.h"

namespace pf {

class BitonicGatherPass {
public:
    BitonicGatherPass();

    void run(const gl::Buffer& pairs, const gl::Buffer& photons, uint32_t count, gl::Buffer& gridPhotons);

private:
    gl::ComputeProgram m_program;
};

}  // namespace pf
