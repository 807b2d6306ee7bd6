// The paper's approximate one-pass photon map build, stencil routing (Purcell et
// al. 2003, §2.2.2; DESIGN.md builder 2), through the raster pipeline:
//   grid tally    grid_count.comp without ranks: each cell's true photon count n
//                 (PhotonMap::cellTotal)
//   stencil init  each cell's S = side^2 slot pixels get stencil values S-1 .. 0
//   stencil route one draw of all photons as points of side pixels over their
//                 cell's block; stencil test GL_EQUAL S-1 with GL_INCR on pass and
//                 fail lets photon k of a cell take slot k, drops it for k >= S
//   collect       slots -> PhotonMap (stencil_collect.comp)
//
// Result: cellStart = key * S for every cell, cellCount = m = min(n, S), the m
// photons in input order from cellStart on (slots past m are stale), grid.counts =
// (given, stored, dropped = given - stored, S), read back into `info` (the build's
// one 48-byte read).
//
// Compensation for dropped photons: in a cell with n > m, each stored photon's
// power is scaled by n / m (exact integers n and m, one float division), so every
// cell carries the flux of all photons that reached it and the radiance estimate
// reads the map like an exact one. The unscaled count lives in PhotonMap::cellTotal
// (uint per cell; BINDING_BUILD_SCRATCH0 during the build, no public binding): do
// not scale by it again. In the paper the stencil itself tracks how many photons
// reached a cell, which saturates at 8 bits; the tally is exact for any n, for one
// atomic per photon.
//
// Limits: side <= 15 (8-bit stencil), cells * S <= kMaxStencilSlots, and the
// layout (stencil_slots.h) must fit the largest framebuffer; otherwise build()
// raises SettingsError (use fewer cells or an exact builder). Needs storage
// buffers in the vertex stage.
#pragma once

#include "photons/grid_count_pass.h"
#include "photons/photon_map_builder.h"
#include "photons/stencil_collect_pass.h"
#include "photons/stencil_init_pass.h"
#include "photons/stencil_route_pass.h"
#include "photons/stencil_slots.h"

namespace pf {

class StencilBuilder final : public PhotonMapBuilder {
public:
    static constexpr uint32_t kDefaultSide = 4;  // 16 slots a cell, 2x the grid's target

    explicit StencilBuilder(uint32_t side = kDefaultSide);
    const char* name() const override { return "stencil"; }
    uint32_t slotsPerCell() const { return m_side * m_side; }
    void build(const gl::Buffer& photons, uint32_t count, const gpu::GpuPhotonGrid& grid,
               PhotonMap& out) override;

private:
    uint32_t m_side;
    int m_maxSize;
    GridCountPass m_tally;
    StencilInitPass m_init;
    StencilRoutePass m_route;
    StencilCollectPass m_collect;
    StencilSlots m_slots;
};

}  // namespace pf
