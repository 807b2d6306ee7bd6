#include "photons/bitonic_sort_pass.h"

#include <bit>
#include <string>

#include "common/check.h"
#include "common/error.h"
#include "gl/dispatch.h"
#include "photons/grow_buffer.h"
#include "shared/bindings.h"

namespace pf {

BitonicSortPass::BitonicSortPass(BitonicVariant variant)
    : m_variant(variant),
      m_keys("photons/bitonic_keys.comp"),
      m_step("photons/bitonic_step.comp") {
    if (variant == BitonicVariant::kShared)
        m_local = gl::ComputeProgram("photons/bitonic_step.comp", {{"BITONIC_LOCAL", "1"}});
}

uint64_t BitonicSortPass::paddedSize(uint32_t count) const {
    if (count == 0) return 0;
    const uint64_t n = std::bit_ceil(uint64_t(count));
    return m_variant == BitonicVariant::kShared && n < kLocalBlock ? kLocalBlock : n;
}

void BitonicSortPass::run(const gl::Buffer& photons, uint32_t count, const gl::Buffer& grid,
                          gl::Buffer& pairs) {
    const uint64_t n = paddedSize(count);
    if (n == 0) return;
    if (n > (uint64_t(1) << 31))
        throw SettingsError("BitonicSortPass::run(): " + std::to_string(count) +
                            " photons exceed the bitonic sort's limit of 2^31");
    growBuffer(pairs, n * 2 * sizeof(uint32_t));

    photons.bindStorage(BINDING_PHOTONS);
    grid.bindStorage(BINDING_PHOTON_GRID);
    pairs.bindStorage(BINDING_BUILD_SCRATCH0);
    m_keys.set("u_count", count);
    m_keys.set("u_padded", GLuint(n));
    gl::dispatch("photons: bitonic keys", m_keys, n);

    const uint32_t half = uint32_t(n / 2);
    if (m_variant == BitonicVariant::kGlobal) {
        for (uint64_t k = 2; k <= n; k <<= 1)
            for (uint64_t j = k >> 1; j > 0; j >>= 1) stage(pairs, half, uint32_t(k), uint32_t(j));
        return;
    }
    // Sort every block in shared memory, then merge: global stages down to the block
    // size, the rest of each merge in shared memory.
    const uint64_t groups = n / kLocalBlock;
    m_local.set("u_pairs", half);
    m_local.set("u_k", GLuint(0));
    gl::dispatch("photons: bitonic local", m_local, groups * WORKGROUP_SIZE);
    for (uint64_t k = 2 * kLocalBlock; k <= n; k <<= 1) {
        for (uint64_t j = k >> 1; j >= kLocalBlock; j >>= 1) stage(pairs, half, uint32_t(k), uint32_t(j));
        m_local.set("u_k", GLuint(k));
        gl::dispatch("photons: bitonic local", m_local, groups * WORKGROUP_SIZE);
    }
}

void BitonicSortPass::stage(gl::Buffer& pairs, uint32_t half, uint32_t k, uint32_t j) {
    pairs.bindStorage(BINDING_BUILD_SCRATCH0);
    m_step.set("u_pairs", half);
    m_step.set("u_k", k);
    m_step.set("u_j", j);
    gl::dispatch("photons: bitonic step", m_step, half);
}

}  // namespace pf
