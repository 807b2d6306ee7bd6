// Bitonic build, step 4: photons into cell order, gridPhotons[i] =
// photons[pairs[i].y], reading the sorted (key, index) pairs (Purcell et al. 2003,
// §2.2.1 sorts the photons themselves; sorting 8-byte pairs and gathering the
// 48-byte photons once moves less data).
// In:  BINDING_BUILD_SCRATCH0 (uvec2 sorted pairs), BINDING_PHOTONS (GpuPhoton[]).
// Out: BINDING_GRID_PHOTONS (GpuPhoton[u_count]).
// Limits: none beyond the buffers' sizes.
#include "lib/dispatch.glsl"
#include "shared/photon_types.h"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_BUILD_SCRATCH0) readonly buffer Pairs { uvec2 pairs[]; };
layout(std430, binding = BINDING_PHOTONS) readonly buffer Photons { GpuPhoton photons[]; };
layout(std430, binding = BINDING_GRID_PHOTONS) writeonly buffer GridPhotons { GpuPhoton gridPhotons[]; };

uniform uint u_count;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    gridPhotons[i] = photons[pairs[i].y];
}
