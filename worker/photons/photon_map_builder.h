// The photon map as the estimate reads it, and the interface of the three GPU
// builders that make it (Purcell et al. 2003, §2.2; DESIGN.md "Photon map build").
//
// | name       | build                                               | exact | order within a cell |
// | ---------- | --------------------------------------------------- | ----- | ------------------- |
// | "bitonic"  | bitonic merge sort of (key, index), binary search   | yes   | input order         |
// | "counting" | atomic counts, prefix sum, scatter                  | yes   | unspecified         |
// | "stencil"  | points routed to per-cell slots by the stencil test | no    | input order         |
//
// Every builder produces, for each cell key (lib/photon_cell.glsl), the range
// [cellStart, cellStart + cellCount) of `photons`. Exact builders match
// buildPhotonGridReference(): cellStart is 0 for empty cells, photons are packed.
// The stencil builder keeps at most S = grid.counts.w photons a cell in fixed slots
// (cellStart = key * S), drops the rest, and compensates in the stored power
// (stencil_builder.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "api/setting_enums.h"
#include "gl/buffer.h"
#include "gl/buffer_texture.h"
#include "shared/photon_types.h"

namespace pf {

struct PhotonMap {
    gl::Buffer grid;                   // one GpuPhotonGrid, counts filled by the build
    gl::Buffer cellStart, cellCount;   // uint per cell
    gl::Buffer photons;                // GpuPhoton in cell order (stencil: cell-major slots)
    // Stencil only: photons that fell into each cell, stored or dropped (uint per
    // cell). Empty for exact builders, where it would equal cellCount.
    gl::Buffer cellTotal;
    gpu::GpuPhotonGrid info{};         // host copy of `grid`
    // The estimate reads cellStart, cellCount and photons through these (its reads
    // differ from lane to lane; lib/scene_buffers.glsl says why that is a texture's
    // job): R32UI, R32UI, RGBA32UI (3 a photon), made by preparePhotonMap.
    gl::BufferTexture cellStartTexels, cellCountTexels, photonTexels;
    // For the estimate (lib/photon_grid.glsl): `grid` to BINDING_PHOTON_GRID, the
    // textures to their TEXUNIT_*.
    void bind() const;
};

class PhotonMapBuilder {
public:
    virtual ~PhotonMapBuilder() = default;
    virtual const char* name() const = 0;
    // photons: a GpuPhoton buffer, bound nowhere in particular, of which the first
    // `count` are valid. grid: the layout (choosePhotonGrid()); its counts are ignored.
    // Buffers of `out` are reallocated only when too small. No host read-back happens
    // except, for the stencil builder, the final 48-byte read of the counts.
    virtual void build(const gl::Buffer& photons, uint32_t count, const gpu::GpuPhotonGrid& grid,
                       PhotonMap& out) = 0;
};

// Sizes `out`'s buffers for `grid`'s cells and `photonSlots` photons (growing only).
// Sizes `out`'s buffers for `grid` and `photonSlots` (growing only) and makes its
// textures over them where a buffer is new.
void preparePhotonMap(PhotonMap& out, const gpu::GpuPhotonGrid& grid, uint64_t photonSlots);

// The builder names makePhotonMapBuilder() accepts (the photonMap setting's).
std::vector<std::string> photonMapBuilderNames();

std::unique_ptr<PhotonMapBuilder> makePhotonMapBuilder(PhotonMapBuilderKind kind);
// "bitonic" | "stencil" | "counting"; anything else raises SettingsError naming them.
std::unique_ptr<PhotonMapBuilder> makePhotonMapBuilder(const std::string& name);

}  // namespace pf
