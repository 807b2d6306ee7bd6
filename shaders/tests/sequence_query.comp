// Test shader: points of the stratified sets of lib/photon_sequence.glsl and
// lib/pixel_sequence.glsl, for tests/gpu/photons/sequence_test.cpp.
//   u_byIndex 1: TEST_OUT[i] = pair u_pair of photon u_first + i of the photon set
//                (u_seed, u_pass, u_kind, u_set)
//   u_byIndex 0: TEST_OUT[i] = that pair of photon u_first in pass u_pass + i (one
//                photon's numbers over many passes: each must be uniform)
//   u_byIndex 2: TEST_OUT[i] = pair u_pair of pixel u_kind's set u_set in pass u_first + i
//   u_byIndex 3: TEST_OUT[i] = pair u_pair of pixel u_first + i's set u_set in pass u_pass
//   out: TEST_OUT[i] = vec4(point, 0, 0)
#include "lib/dispatch.glsl"
#include "lib/photon_sequence.glsl"
#include "lib/pixel_sequence.glsl"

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
    vec2 point;
    if (u_byIndex == 2u) {
        point = pixelSequencePair(u_seed, 0u, u_first + i, u_kind, u_set, u_pair);
    } else if (u_byIndex == 3u) {
        point = pixelSequencePair(u_seed, 0u, u_pass, u_first + i, u_set, u_pair);
    } else {
        uint index = u_byIndex != 0u ? u_first + i : u_first;
        uint pass = u_byIndex != 0u ? u_pass : u_pass + i;
        point = sequencePair(index, sequenceSeed(u_seed, pass, u_kind, u_set), u_pair);
    }
    points[i] = vec4(point, 0.0, 0.0);
}
