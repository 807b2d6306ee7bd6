// Test shader: every invocation of a 1-D dispatch writes its own index, so the test
// sees each index in [0, u_count) exactly once, across the x/y wrap of large counts.
#include "lib/dispatch.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_OUT) buffer Out { uint hits[]; };
uniform uint u_count;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    atomicAdd(hits[i], 1u);
}
