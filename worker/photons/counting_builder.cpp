#include "photons/counting_builder.h"

#include "common/check.h"
#include "photons/grow_buffer.h"

namespace pf {

CountingBuilder::CountingBuilder() : m_count(true) {}

void CountingBuilder::build(const gl::Buffer& photons, uint32_t count, const gpu::GpuPhotonGrid& grid,
                            PhotonMap& out) {
    PF_CHECK_LE(size_t(count) * sizeof(gpu::GpuPhoton), photons.size());
    preparePhotonMap(out, grid, count);
    growBuffer(m_ranks, size_t(count) * sizeof(uint32_t));

    // An exact build stores every photon, so the counts are known without a read.
    out.info = grid;
    out.info.counts = glm::uvec4(count, count, 0, 0);
    out.grid.uploadValue(out.info);

    m_count.run(photons, count, out.grid, out.cellCount, &m_ranks);
    m_scan.run(out.cellCount, out.cellStart, grid.dims.w, true);
    m_scatter.run(photons, count, out.grid, out.cellStart, m_ranks, out.photons);
}

}  // namespace pf
