// Test shader: points of lib/photon_sequence.glsl's stratified sets, for
// tests/gpu/photons/photon_sequence_test.cpp.
//   u_byIndex 1: TEST_OUT[i] = pair u_pair of point u_first + i of set (u_seed, u_pass,
//                u_kind, u_set)
//   u_byIndex 0: TEST_OUT[i] = point u_first of the set of pass u_pass + i (one photon's
//                numbers over many passes: each must be uniform)
//   out: TEST_OUT[i] = vec4(point, 0, 0)
#include "lib/dispatch.glsl"
#include "lib/photon_sequence.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Out { vec4 points[]; };

uniform uint u_count;
uniform uint u_first;
uniform uint u_seed;
uniform uint u_pass;
uniform uint u_kind;
uniform uint u_set;
uniform uint u_pair;
uniform uint u_byIndex;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    uint index = u_byIndex != 0u ? u_first + i : u_first;
    uint pass = u_byIndex != 0u ? u_pass : u_pass + i;
    points[i] = vec4(sequencePair(index, sequenceSeed(u_seed, pass, u_kind, u_set), u_pair), 0.0, 0.0);
}
