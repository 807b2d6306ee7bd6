// Test shader: offsetRayOrigin() of each query, for tests/gpu/bvh/bvh_trace_test.cpp
// to compare bit for bit with the C++ twin (worker/bvh/ray_offset.cpp).
//   in:  TEST_IN vec4[2 * u_count]: (p, sceneScale), (n, unused)
//   out: TEST_OUT vec4[u_count]: (offset p, 0)
#include "lib/dispatch.glsl"
#include "lib/ray_offset.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_IN) readonly buffer Queries { vec4 queries[]; };
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Results { vec4 results[]; };
uniform uint u_count;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    vec4 p = queries[2u * i];
    vec4 n = queries[2u * i + 1u];
    results[i] = vec4(offsetRayOrigin(p.xyz, n.xyz, p.w), 0.0);
}
