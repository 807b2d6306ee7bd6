// Bitonic build, step 1: the (cell key, photon index) pairs the sort orders
// (Purcell et al. 2003, §2.2.1 sorts photons by cell). Sorting the pair, not the
// key alone, makes the sort stable: photons keep input order within a cell.
// The array is padded to u_padded (a power of two) with the sentinel
// (0xffffffff, 0xffffffff), which sorts after every real pair.
// In:  BINDING_PHOTONS (GpuPhoton[u_count]), BINDING_PHOTON_GRID.
// Out: BINDING_BUILD_SCRATCH0 (uvec2 pairs[u_padded]).
// Limits: u_padded <= 2^31 (the sort's index arithmetic is 32-bit).
#include "lib/dispatch.glsl"
#include "lib/photon_cell.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_PHOTONS) readonly buffer Photons { GpuPhoton photons[]; };
layout(std430, binding = BINDING_PHOTON_GRID) readonly buffer Grid { GpuPhotonGrid grid; };
layout(std430, binding = BINDING_BUILD_SCRATCH0) writeonly buffer Pairs { uvec2 pairs[]; };

uniform uint u_count;
uniform uint u_padded;

void main() {
    uint i = globalIndex();
    if (i >= u_padded) return;
    pairs[i] = i < u_count ? uvec2(photonKeyOf(grid, photons[i].position.xyz), i) : uvec2(0xffffffffu);
}
