#include "photons/bitonic_gather_pass.h"

#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

BitonicGatherPass::BitonicGatherPass() : m_program("photons/bitonic_gather.comp") {}

void BitonicGatherPass::run(const gl::Buffer& pairs, const gl::Buffer& photons, uint32_t count,
                            gl::Buffer& gridPhotons) {
    pairs.bindStorage(BINDING_BUILD_SCRATCH0);
    photons.bindStorage(BINDING_PHOTONS);
    gridPhotons.bindStorage(BINDING_GRID_PHOTONS);
    m_program.set("u_count", count);
    gl::dispatch("photons: bitonic gather", m_program, count);
}

}  // namespace pf
