// Counting build, step 3 of 3: each photon to its place in cell order,
// gridPhotons[cellStart[key] + rank] = photons[i], where rank came from grid_count
// and cellStart from grid_scan (Purcell et al. 2003, §2.2 layout: a cell's photons
// are contiguous).
// In:  BINDING_PHOTONS (GpuPhoton[u_count]), BINDING_PHOTON_GRID,
//      BINDING_CELL_START (exclusive prefix sum of the counts),
//      BINDING_BUILD_SCRATCH0 (uint rank per photon).
// Out: BINDING_GRID_PHOTONS (GpuPhoton[u_count]).
// Limits: the key is recomputed from the position, with the same math as grid_count.
#include "lib/dispatch.glsl"
#include "lib/photon_cell.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_PHOTONS) readonly buffer Photons { GpuPhoton photons[]; };
layout(std430, binding = BINDING_PHOTON_GRID) readonly buffer Grid { GpuPhotonGrid grid; };
layout(std430, binding = BINDING_CELL_START) readonly buffer CellStart { uint cellStart[]; };
layout(std430, binding = BINDING_BUILD_SCRATCH0) readonly buffer Ranks { uint ranks[]; };
layout(std430, binding = BINDING_GRID_PHOTONS) writeonly buffer GridPhotons { GpuPhoton gridPhotons[]; };

uniform uint u_count;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    GpuPhoton photon = photons[i];
    uint key = photonKeyOf(grid, photon.position.xyz);
    gridPhotons[cellStart[key] + ranks[i]] = photon;
}
