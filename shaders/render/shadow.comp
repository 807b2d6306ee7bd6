// Visibility of every queued shadow ray; an unoccluded one adds its contribution to
// its path's radiance. Each path has at most one shadow ray per bounce, so the add
// needs no atomics.
//   in:  SHADOW_RAYS[0 .. queue.shadowCount), TRIANGLES, BVH_NODES
//   out: PASS_RADIANCE[path] += contribution
#define WAVEFRONT_SHADOW
#define WAVEFRONT_RADIANCE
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
    if (i >= queue.shadowCount) return;
    GpuShadowRay s = shadowRays[i];
    if (!traceAny(s.origin.xyz, s.direction.xyz, 0.0, s.origin.w))
        passRadiance[s.meta.x].rgb += s.contribution.rgb;
}
