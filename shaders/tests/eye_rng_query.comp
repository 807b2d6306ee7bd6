// Test shader: the first two numbers of eyeVertexRng() (lib/eye_rng.glsl) for
// invocation i = pixel + 4 (depth + 4 layer), pixels and depths 0..3, layers
// 0..u_layers-1, for tests/gpu/render/sampling_test.cpp.
//   out: TEST_OUT[i] = vec4(u0, u1, 0, 0)
#include "lib/dispatch.glsl"
#include "lib/eye_rng.glsl"
#include "shared/bindings.h"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Out { vec4 numbers[]; };

uniform uint u_layers;

void main() {
    uint i = globalIndex();
    if (i >= 16u * u_layers) return;
    uint pixel = i % 4u, depth = (i / 4u) % 4u, layer = i / 16u;
    Rng rng = eyeVertexRng(5u, 2u, pixel, depth, layer);
    numbers[i] = vec4(rngNext2(rng), 0.0, 0.0);
}
