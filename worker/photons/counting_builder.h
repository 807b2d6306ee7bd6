// The modern exact photon map build (DESIGN.md builder 3): grid_count (atomic cell
// counts and per-photon ranks) -> grid_scan (exclusive prefix sum of the counts,
// which is each cell's first photon) -> grid_scatter (photon to cellStart + rank).
// Three dispatches plus the scan's levels, O(photons + cells) work.
//
// cellStart and cellCount equal buildPhotonGridReference() exactly (cellStart is 0
// for empty cells). Within a cell the order of photons is the order in which the
// count pass's atomics ran, so it may differ from input order and between runs; a
// cell holds the same photons either way. Use "bitonic" where the order matters.
#pragma once

#include "gl/buffer.h"
#include "photons/grid_count_pass.h"
#include "photons/grid_scan_pass.h"
#include "photons/grid_scatter_pass.h"
#include "photons/photon_map_builder.h"

namespace pf {

class CountingBuilder final : public PhotonMapBuilder {
public:
    CountingBuilder();
    const char* name() const override { return "counting"; }
    void build(const gl::Buffer& photons, uint32_t count, const gpu::GpuPhotonGrid& grid,
               PhotonMap& out) override;

private:
    GridCountPass m_count;
    GridScanPass m_scan;
    GridScatterPass m_scatter;
    gl::Buffer m_ranks;  // uint per photon
};

}  // namespace pf
