// Binds and dispatches shaders/photons/bitonic_keys.comp and bitonic_step.comp:
// the (cell key, photon index) pairs of the photons, sorted on the GPU by the
// bitonic merge sort (Purcell et al. 2003, §2.2.1). The keys step is the sort's
// input stage, so both shaders belong to this one pass.
//
// Variants (measured against each other in tests/gpu/photons):
// - kGlobal: the paper's network, one dispatch per stage: log2(n)(log2(n)+1)/2
//   dispatches for n pairs (171 for 2^18).
// - kShared: stages of distance j < kLocalBlock run inside a work group's shared
//   memory, kLocalBlock pairs per group: one dispatch sorts every block, then for
//   each merge size k > kLocalBlock the stages j >= kLocalBlock are dispatched one by
//   one and the rest in one local dispatch (45 dispatches for 2^18). The default,
//   for hardware GPUs, where it saves most global memory passes; llvmpipe runs it
//   about 2-3x slower than kGlobal, since its barriers are expensive.
#pragma once

#include <cstdint>

#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "shared/photon_build.h"

namespace pf {

enum class BitonicVariant { kGlobal, kShared };

class BitonicSortPass {
public:
    static constexpr uint32_t kLocalBlock = BITONIC_BLOCK;

    explicit BitonicSortPass(BitonicVariant variant = BitonicVariant::kShared);

    // The pair count the sort of `count` photons uses: the next power of two
    // (at least kLocalBlock for kShared); 0 for 0.
    uint64_t paddedSize(uint32_t count) const;

    // Writes paddedSize(count) pairs to `pairs` (uvec2 each, grown as needed) and
    // sorts them by (key, index); the first `count` are the photons'.
    void run(const gl::Buffer& photons, uint32_t count, const gl::Buffer& grid, gl::Buffer& pairs);

private:
    void stage(gl::Buffer& pairs, uint32_t half, uint32_t k, uint32_t j);

    BitonicVariant m_variant;
    gl::ComputeProgram m_keys;
    gl::ComputeProgram m_step;
    gl::ComputeProgram m_local;
};

}  // namespace pf
