// The radius a photon-map query gathers within: the estimator's radius, or less where
// a surface lies closer than that straight above the query point.
//   reads: the scene's BVH (lib/bvh_traverse.glsl; the alpha test too where the shader
//          defined it first)
// A density estimate averages the photons of a disc around the point. Where something
// covers the point at a height h below the radius — the ceiling above a light panel
// hung under it, the floor under a sofa, the inside of a slit — the disc reaches past
// the cover's edge into light that cannot reach the point, and the estimate leaks it
// in: the Cornell box's ceiling above its light read 10x the reference along the
// panel's edge, 39% of the image's relMSE at 64 passes (bench/README.md, "Gathers
// stop under covers"). A disc of radius h stays under the cover. The cost is one short
// closest-hit ray a query (render/shade.comp traces it once, as far as the widest such
// radius of the pass; each map's estimate takes the smaller of the two). Where nothing
// lies within the radius the estimate is unchanged, and once the progressive radius
// shrinks below h the cover stops mattering, so the estimate converges as before.
// Covers seen at a slant (a wall leaning over the point) count only where the normal
// meets them; a cover beside the normal is not looked for.
#ifndef PF_LIB_GATHER_RADIUS_GLSL
#define PF_LIB_GATHER_RADIUS_GLSL

#include "lib/bvh_traverse.glsl"
#include "lib/ray_offset.glsl"

// p: the query point; ng: the unit geometric normal on the side the query looks from;
// offsetScale: rayOffsetScale of p's triangle (lib/ray_offset.glsl).
float gatherRadius(vec3 p, vec3 ng, float offsetScale, float radius) {
    if (!(radius > 0.0) || isinf(radius)) return radius;
    GpuHit h;
    return traceClosest(offsetRayOrigin(p, ng, offsetScale), ng, 0.0, radius, h) ? h.t : radius;
}

#endif
