#include "photons/grid_scan_pass.h"

#include "common/check.h"
#include "gl/dispatch.h"
#include "photons/grow_buffer.h"

namespace pf {

GridScanPass::GridScanPass()
    : m_blocks("photons/grid_scan.comp"), m_add("photons/grid_scan.comp", {{"SCAN_ADD", "1"}}) {}

void GridScanPass::run(const gl::Buffer& values, gl::Buffer& sums, uint32_t count, bool emptyIsZero) {
    PF_CHECK_NE(values.id(), sums.id());
    PF_CHECK_LE(size_t(count) * sizeof(uint32_t), values.size());
    PF_CHECK_LE(size_t(count) * sizeof(uint32_t), sums.size());
    if (count == 0) return;
    // Every level exists before the recursion, which holds references into m_levels.
    size_t levels = 0;
    for (uint32_t n = count; n > 1; n = (n + kBlock - 1) / kBlock) ++levels;
    if (m_levels.size() < levels + 1) m_levels.resize(levels + 1);
    scanLevel(values, sums, count, 0, emptyIsZero);
}

void GridScanPass::scanLevel(const gl::Buffer& values, gl::Buffer& sums, uint32_t count,
                             size_t level, bool emptyIsZero) {
    const uint32_t blocks = (count + kBlock - 1) / kBlock;
    PF_CHECK_LT(level, m_levels.size());
    growBuffer(m_levels[level].totals, blocks * sizeof(uint32_t));
    growBuffer(m_levels[level].scanned, blocks * sizeof(uint32_t));

    // Scan each block; a single block is already the final answer.
    values.bindStorage(BINDING_BUILD_SCRATCH0);
    sums.bindStorage(BINDING_BUILD_SCRATCH1);
    m_levels[level].totals.bindStorage(BINDING_BUILD_SCRATCH2);
    m_blocks.set("u_count", count);
    m_blocks.set("u_zeroEmpty", GLuint(emptyIsZero && blocks == 1));
    gl::dispatch("photons: grid scan blocks", m_blocks, uint64_t(blocks) * WORKGROUP_SIZE);
    if (blocks == 1) return;

    // Scan the block totals, then add each block's offset back.
    scanLevel(m_levels[level].totals, m_levels[level].scanned, blocks, level + 1, false);
    values.bindStorage(BINDING_BUILD_SCRATCH0);
    sums.bindStorage(BINDING_BUILD_SCRATCH1);
    m_levels[level].scanned.bindStorage(BINDING_BUILD_SCRATCH2);
    m_add.set("u_count", count);
    m_add.set("u_zeroEmpty", GLuint(emptyIsZero));
    gl::dispatch("photons: grid scan add", m_add, uint64_t(blocks) * WORKGROUP_SIZE);
}

}  // namespace pf
