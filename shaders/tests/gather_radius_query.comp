// Test shader: lib/gather_radius.glsl's gatherRadius for each query against the bound
// BVH, for tests/gpu/bvh/gather_radius_test.cpp.
//   in:  TEST_IN GatherRadiusQuery[u_count], the scene's triangles and nodes
//        (lib/scene_buffers.glsl)
//   out: TEST_OUT float[u_count]
#include "lib/dispatch.glsl"
#include "lib/gather_radius.glsl"

struct GatherRadiusQuery {
    vec4 position;  // xyz, w offset scale
    vec4 normal;    // xyz unit geometric normal, w the estimator's radius
};

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_IN) readonly buffer Queries { GatherRadiusQuery queries[]; };
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Results { float results[]; };
uniform uint u_count;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    GatherRadiusQuery q = queries[i];
    results[i] = gatherRadius(q.position.xyz, q.normal.xyz, q.position.w, q.normal.w);
}
