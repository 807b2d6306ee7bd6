// Counting build, step 1 of 3 (grid_count -> grid_scan -> grid_scatter): the number
// of photons in each grid cell, and with GRID_COUNT_RANKS each photon's rank within
// its cell, which is the value its atomicAdd on the cell's count returned. The
// stencil builder runs it without ranks to tally each cell's true photon count.
// Purcell et al. 2003, §2.2 builds the grid by sorting; this is the modern exact
// alternative (count, prefix sum, scatter).
// In:  BINDING_PHOTONS (GpuPhoton[u_count]), BINDING_PHOTON_GRID (GpuPhotonGrid).
// Out: BINDING_CELL_COUNT (uint per cell, zero on entry),
//      BINDING_BUILD_SCRATCH0 (uint rank per photon, with GRID_COUNT_RANKS).
// Limits: ranks follow the order in which the atomics ran, so photons keep no fixed
// order within a cell; counts are exact up to 2^32 - 1 photons a cell.
#include "lib/dispatch.glsl"
#include "lib/photon_cell.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_PHOTONS) readonly buffer Photons { GpuPhoton photons[]; };
layout(std430, binding = BINDING_PHOTON_GRID) readonly buffer Grid { GpuPhotonGrid grid; };
layout(std430, binding = BINDING_CELL_COUNT) buffer CellCount { uint cellCount[]; };
#ifdef GRID_COUNT_RANKS
layout(std430, binding = BINDING_BUILD_SCRATCH0) writeonly buffer Ranks { uint ranks[]; };
#endif

uniform uint u_count;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    uint key = photonKeyOf(grid, photons[i].position.xyz);
    uint rank = atomicAdd(cellCount[key], 1u);
#ifdef GRID_COUNT_RANKS
    ranks[i] = rank;
#endif
}
