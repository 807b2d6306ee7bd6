// Test shader: draws samples from the routines of lib/sampling.glsl with the
// project's RNG, for the chi-square tests in tests/gpu/render/sampling_test.cpp.
//   u_routine: 0 cosine hemisphere about +z, 1 uniform sphere, 2 uniform cone about +z
//   (cos max = u_param), 3 triangle barycentrics (b1, b2, 0)
//   out: TEST_OUT[i] = vec4(sample, 0)
#include "lib/dispatch.glsl"
#include "lib/rng.glsl"
#include "lib/sampling.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Out { vec4 samples[]; };

uniform uint u_count;
uniform uint u_routine;
uniform float u_param;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    Rng rng = rngCreate(7u, 0u, i, 3u);
    vec2 u = rngNext2(rng);
    vec3 s;
    if (u_routine == 0u) s = sampleCosineHemisphere(vec3(0.0, 0.0, 1.0), u);
    else if (u_routine == 1u) s = sampleUniformSphere(u);
    else if (u_routine == 2u) s = sampleUniformCone(vec3(0.0, 0.0, 1.0), u_param, u);
    else s = vec3(sampleTriangleBarycentrics(u), 0.0);
    samples[i] = vec4(s, 0.0);
}
