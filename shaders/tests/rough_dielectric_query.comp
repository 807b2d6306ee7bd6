// Test shader: the rough dielectric of lib/rough_dielectric.glsl, for the chi-square
// and energy tests in tests/gpu/render/rough_dielectric_test.cpp. eta = u_eta,
// alpha = u_alpha, wo = u_wo.xyz in the shading frame.
//   u_mode 0: TEST_OUT[2i] = (roughDielectricSample wi, valid), TEST_OUT[2i+1] =
//             (weight, pdf, reflected, 0)
//   u_mode 1: TEST_OUT[2i] = (roughDielectricEval(wo, wi), roughDielectricPdf(wo, wi), 0, 0),
//             wi = TEST_IN[i].xyz, TEST_OUT[2i+1] = 0
//   u_mode 2, 3: the same for the thin wall (roughThinWallSample, roughThinWallEval / Pdf)
#include "lib/dispatch.glsl"
#include "lib/rng.glsl"
#include "lib/rough_dielectric.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_IN) readonly buffer In { vec4 inputs[]; };
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Out { vec4 outputs[]; };

uniform uint u_count;
uniform uint u_mode;
uniform uint u_seed;
uniform vec4 u_wo;
uniform float u_eta;
uniform float u_alpha;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    vec3 wo = u_wo.xyz;
    Rng rng = rngCreate(u_seed, 0u, i, 7u);
    if (u_mode == 0u || u_mode == 2u) {
        vec3 u = vec3(rngNext(rng), rngNext2(rng));
        RoughDielectricSample s = u_mode == 0u ? roughDielectricSample(wo, u_eta, u_alpha, u)
                                               : roughThinWallSample(wo, u_eta, u_alpha, u);
        outputs[2u * i] = vec4(s.wi, s.valid ? 1.0 : 0.0);
        outputs[2u * i + 1u] = vec4(s.weight, s.pdf, s.reflected ? 1.0 : 0.0, 0.0);
    } else {
        vec3 wi = inputs[i].xyz;
        bool thin = u_mode == 3u;
        float f = thin ? roughThinWallEval(wo, wi, u_eta, u_alpha) : roughDielectricEval(wo, wi, u_eta, u_alpha);
        float pdf = thin ? roughThinWallPdf(wo, wi, u_eta, u_alpha) : roughDielectricPdf(wo, wi, u_eta, u_alpha);
        outputs[2u * i] = vec4(f, pdf, 0.0, 0.0);
        outputs[2u * i + 1u] = vec4(0.0);
    }
}
