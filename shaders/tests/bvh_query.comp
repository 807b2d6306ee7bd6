// Test shader: closest hit and any hit of each query ray against the bound BVH, for
// tests/gpu/bvh/bvh_trace_test.cpp to compare with the CPU brute force.
//   in:  TEST_IN BvhQuery[u_count] (origin.w = tmin, direction.w = tmax),
//        TRIANGLES and BVH_NODES as declared by lib/bvh_traverse.glsl
//   out: TEST_OUT BvhQueryResult[u_count]
#include "lib/dispatch.glsl"
#include "lib/bvh_traverse.glsl"

struct BvhQuery {
    vec4 origin;     // xyz, w = tmin
    vec4 direction;  // xyz (need not be unit), w = tmax
};

struct BvhQueryResult {
    GpuHit closest;
    uint anyHit;  // traceAny's answer, 0 or 1
    uint pad0;
    uint pad1;
    uint pad2;
};

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_IN) readonly buffer Queries {
    BvhQuery queries[];
};
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Results {
    BvhQueryResult results[];
};
uniform uint u_count;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    BvhQuery q = queries[i];
    BvhQueryResult r;
    vec3 o = q.origin.xyz, d = q.direction.xyz;
    traceClosest(o, d, q.origin.w, q.direction.w, r.closest);
    r.anyHit = traceAny(o, d, q.origin.w, q.direction.w) ? 1u : 0u;
    r.pad0 = 0u;
    r.pad1 = 0u;
    r.pad2 = 0u;
    results[i] = r;
}
