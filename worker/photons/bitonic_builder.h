// The paper's exact photon map build (Purcell et al. 2003, §2.2.1; DESIGN.md
// builder 1): bitonic merge sort of (cell key, photon index) pairs padded to a
// power of two (bitonic_sort_pass.h), a binary search per cell for its first
// photon and its count (cell_search_pass.h), and a gather of the photons into cell
// order (bitonic_gather_pass.h). O(n log^2 n) work in O(log^2 n) dispatches.
//
// cellStart, cellCount and the photons equal buildPhotonGridReference() exactly:
// the index in the pair makes the sort stable, so photons keep input order within
// a cell, and the map is the same on every run.
#pragma once

#include "gl/buffer.h"
#include "photons/bitonic_gather_pass.h"
#include "photons/bitonic_sort_pass.h"
#include "photons/cell_search_pass.h"
#include "photons/photon_map_builder.h"

namespace pf {

class BitonicBuilder final : public PhotonMapBuilder {
public:
    explicit BitonicBuilder(BitonicVariant variant = BitonicVariant::kShared);
    const char* name() const override { return "bitonic"; }
    void build(const gl::Buffer& photons, uint32_t count, const gpu::GpuPhotonGrid& grid,
               PhotonMap& out) override;

private:
    BitonicSortPass m_sort;
    CellSearchPass m_search;
    BitonicGatherPass m_gather;
    gl::Buffer m_pairs;  // uvec2 (key, index) per padded photon
};

}  // namespace pf
