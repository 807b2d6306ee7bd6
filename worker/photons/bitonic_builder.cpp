#include "photons/bitonic_builder.h"

#include "common/check.h"

namespace pf {

BitonicBuilder::BitonicBuilder(BitonicVariant variant) : m_sort(variant) {}

void BitonicBuilder::build(const gl::Buffer& photons, uint32_t count, const gpu::GpuPhotonGrid& grid,
                           PhotonMap& out) {
    PF_CHECK_LE(size_t(count) * sizeof(gpu::GpuPhoton), photons.size());
    preparePhotonMap(out, grid, count);

    // An exact build stores every photon, so the counts are known without a read.
    out.info = grid;
    out.info.counts = glm::uvec4(count, count, 0, 0);
    out.grid.uploadValue(out.info);

    m_sort.run(photons, count, out.grid, m_pairs);
    if (!m_pairs) m_pairs = gl::Buffer(0);  // count == 0: the search still binds it
    m_search.run(m_pairs, count, grid.dims.w, out.cellStart, out.cellCount);
    m_gather.run(m_pairs, photons, count, out.photons);
}

}  // namespace pf
