// Test shader: the environment light's sampler and pdf (lib/environment_light.glsl) on
// the tables bound at TEXUNIT_ENVIRONMENT and TEXUNIT_ENVIRONMENT_CDF, for
// tests/gpu/render/environment_light_test.cpp, which checks them against the C++ twins
// (render/environment_map.h) and by chi-square.
//   u_size: the image's width and height; u_rotation: cos, sin of its rotation
//   out: TEST_OUT[2i] = (sampled direction, its pdf), TEST_OUT[2i + 1] = (radiance
//        there, environmentPdf of the direction)
#include "lib/dispatch.glsl"
#include "lib/rng.glsl"
#include "lib/environment_light.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Out { vec4 samples[]; };

uniform uint u_count;
uniform uint u_width;
uniform uint u_height;
uniform vec4 u_rotation;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    GpuLight l;
    l.position = vec4(0.0);
    l.direction = vec4(u_rotation.xy, 0.0, 0.0);
    l.radiance = vec4(1.0);
    l.params = vec4(1.0, 1.0, 0.0, 0.0);
    l.meta = uvec4(LIGHT_ENVIRONMENT, u_width, u_height, 0u);
    Rng rng = rngCreate(29u, 0u, i, 5u);
    float pdf;
    vec3 w = sampleEnvironment(l, rngNext2(rng), pdf);
    samples[2u * i] = vec4(w, pdf);
    samples[2u * i + 1u] = vec4(environmentRadiance(l, w), environmentPdf(l, w));
}
