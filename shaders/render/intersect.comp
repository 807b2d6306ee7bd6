// Closest hit of every queued eye ray against the scene BVH.
//   in:  RAYS_IN[0 .. queue.rayCount), TRIANGLES, BVH_NODES
//   out: HITS[i] (triangle = NO_HIT when the ray leaves the scene)
#define WAVEFRONT_RAYS
#include "lib/dispatch.glsl"
#include "lib/wavefront.glsl"
#ifndef HAS_ALPHA_MASK
#define HAS_ALPHA_MASK 1
#endif
// The alpha test before the traversal: it defines the traversal's hit filter.
#if HAS_ALPHA_MASK
#include "lib/alpha_mask.glsl"
#endif
#include "lib/bvh_traverse.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;

void main() {
    uint i = globalIndex();
    if (i >= queue.rayCount) return;
    GpuRay ray = raysIn[i];
    GpuHit hit;
    if (!traceClosest(ray.origin.xyz, ray.direction.xyz, 0.0, 3.0e38, hit)) {
        hit.t = 3.0e38;
        hit.triangle = NO_HIT;
        hit.b1 = 0.0;
        hit.b2 = 0.0;
    }
    hits[i] = hit;
}
