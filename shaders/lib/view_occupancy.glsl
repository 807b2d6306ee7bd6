// Where eye paths read the photon maps (shared/emission_guide.h): a voxel grid over the
// scene's bounds whose words hold the sides (six axis directions) of the surfaces that
// estimate queries stood on this pass. A photon is useful when it lies in such a voxel
// on a surface facing one of those sides, so the outside of a zero-thickness wall does
// not count for the room behind it.
#ifndef PF_LIB_VIEW_OCCUPANCY_GLSL
#define PF_LIB_VIEW_OCCUPANCY_GLSL

#include "lib/frame.glsl"
#include "shared/emission_guide.h"

// The side bits of a unit normal: +x, -x, +y, -y, +z, -z for each component beyond 0.3.
uint normalSideBits(vec3 n) {
    const float t = 0.3;
    uint b = 0u;
    if (n.x > t) b |= 1u;
    if (n.x < -t) b |= 2u;
    if (n.y > t) b |= 4u;
    if (n.y < -t) b |= 8u;
    if (n.z > t) b |= 16u;
    if (n.z < -t) b |= 32u;
    return b;
}

uint occupancyVoxel(vec3 p) {
    vec3 lo = frame.sceneBoundsMin.xyz, extent = max(frame.sceneBoundsMax.xyz - lo, vec3(0.0));
    float cell = max(max(extent.x, extent.y), max(extent.z, 1e-30)) / float(VIEW_OCCUPANCY_RES);
    ivec3 dims = clamp(ivec3(ceil(extent / cell)), ivec3(1), ivec3(VIEW_OCCUPANCY_RES));
    ivec3 c = clamp(ivec3(floor((p - lo) / cell)), ivec3(0), dims - 1);
    return uint(c.x + dims.x * (c.y + dims.y * c.z));
}

#endif
