// Which of a pass's stored photons ended where eye paths read the map (issue 32): a
// photon is useful when the view occupancy (lib/view_occupancy.glsl) has a query on its
// side of the surface in its voxel. Counted per map, and per guide cell for photons a
// guide emitted: what the guide learns from (emission_guide_learn.comp).
//   in:  PHOTONS[0 .. u_count) (the tracer's caustic or global buffer), VIEW_OCCUPANCY
//   out: GUIDE_COUNTS[guide * CELLS + cell] += 1 per useful guided photon,
//        GUIDE_STATS (GUIDE_STAT_*_USEFUL of map u_map; per guide)
#include "lib/dispatch.glsl"
#include "lib/view_occupancy.glsl"
#include "shared/photon_types.h"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_PHOTONS) readonly restrict buffer Photons { GpuPhoton photons[]; };
layout(std430, binding = BINDING_VIEW_OCCUPANCY) readonly restrict buffer Occupancy { uint occupancy[]; };
layout(std430, binding = BINDING_GUIDE_COUNTS) restrict buffer Counts { uint guideCounts[]; };
layout(std430, binding = BINDING_GUIDE_STATS) restrict buffer Stats { uint guideStats[]; };

uniform uint u_count;
uniform uint u_map;     // 0 global, 1 caustic
uniform uint u_guides;  // guides in GUIDE_COUNTS

shared uint s_useful;

void main() {
    if (gl_LocalInvocationIndex == 0u) s_useful = 0u;
    barrier();
    uint i = globalIndex();
    if (i < u_count) {
        GpuPhoton p = photons[i];
        uint side = floatBitsToUint(p.position.w) & 63u;
        bool useful = (occupancy[occupancyVoxel(p.position.xyz)] & side) != 0u;
        if (useful) atomicAdd(s_useful, 1u);
        uint tag = floatBitsToUint(p.power.w) & PHOTON_TAG_MASK;
        uint guide = tag >> PHOTON_TAG_CELL_BITS;
        if (useful && guide != 0u && guide <= u_guides) {
            uint cell = tag & ((1u << PHOTON_TAG_CELL_BITS) - 1u);
            atomicAdd(guideCounts[(guide - 1u) * uint(EMISSION_GUIDE_CELLS) + cell], 1u);
            atomicAdd(guideStats[GUIDE_STAT_PER_GUIDE + guide - 1u], 1u);
        }
    }
    barrier();
    if (gl_LocalInvocationIndex == 0u && s_useful > 0u)
        atomicAdd(guideStats[u_map == 0u ? uint(GUIDE_STAT_GLOBAL_USEFUL) : uint(GUIDE_STAT_CAUSTIC_USEFUL)], s_useful);
}
