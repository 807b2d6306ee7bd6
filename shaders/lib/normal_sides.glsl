// The side bits of a unit normal: +x, -x, +y, -y, +z, -z for each component beyond 0.3.
// A stored photon carries its surface's (photon_scatter.comp), the view occupancy marks
// the eye's (lib/view_occupancy.glsl), and the emission guide's usefulness pass
// compares the two (photon_usefulness.comp).
#ifndef PF_LIB_NORMAL_SIDES_GLSL
#define PF_LIB_NORMAL_SIDES_GLSL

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

#endif
