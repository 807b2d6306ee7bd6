// Photon sets and grids for the builder tests, and the built map read back to the
// host. Every case is deterministic (fixed seeds).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "photons/photon_map_builder.h"
#include "shared/photon_types.h"

namespace pf::test {

// A grid of `dims` cubic cells of side `cell` from `origin`.
gpu::GpuPhotonGrid gridOf(glm::uvec3 dims, float cell, glm::vec3 origin = glm::vec3(0));
// The builders' small case: 8 x 5 x 3 cells of 0.25 off the origin, 120 cells.
inline gpu::GpuPhotonGrid smallGrid() { return gridOf({8, 5, 3}, 0.25f, {-1.0f, 0.5f, 2.0f}); }

// A photon at p with random power and direction and flag bits (caustic or not).
gpu::GpuPhoton photonAt(glm::vec3 p, uint32_t seed);

// Photons spread uniformly over the grid's box.
std::vector<gpu::GpuPhoton> randomPhotons(uint32_t count, const gpu::GpuPhotonGrid& grid, uint32_t seed);

// Photons on every cell boundary plane along each axis, the grid's outer faces
// and max corner included, plus a few just outside the box.
std::vector<gpu::GpuPhoton> boundaryPhotons(const gpu::GpuPhotonGrid& grid);

bool sameBits(const glm::vec4& a, const glm::vec4& b);
bool sameBits(const gpu::GpuPhoton& a, const gpu::GpuPhoton& b);
// A total order on photon bit patterns, to compare cells as multisets.
bool bitsLess(const gpu::GpuPhoton& a, const gpu::GpuPhoton& b);

struct HostMap {
    gpu::GpuPhotonGrid grid{};  // read from the map's grid buffer
    std::vector<uint32_t> cellStart, cellCount, cellTotal;
    std::vector<gpu::GpuPhoton> photons;
};
// Reads `map` back; photonSlots photons (count, or cells * S for stencil).
HostMap download(const PhotonMap& map, size_t photonSlots);

}  // namespace pf::test
