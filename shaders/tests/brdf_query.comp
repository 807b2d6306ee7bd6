// Test shader: the glTF BRDF (lib/gltf_brdf.glsl) and its GGX routines
// (lib/microfacet.glsl), for the chi-square, furnace and reciprocity tests in
// tests/gpu/render/brdf_test.cpp. The BRDF is u_base (rgb baseColor, w metallic),
// u_layer (rgb F0, w specular), alpha u_alpha; wo = u_wo.xyz in the shading frame.
//   u_mode 0: TEST_OUT[2i] = (brdfSample wi, valid), TEST_OUT[2i+1] = (weight, pdf)
//   u_mode 1: TEST_OUT[2i] = (brdfEval(wo, wi), brdfPdf(wo, wi)), wi = TEST_IN[i].xyz,
//             TEST_OUT[2i+1] = (brdfEval(wi, wo), brdfPdf(wi, wo)) (reciprocity)
//   u_mode 2: TEST_OUT[2i] = (sampleGgxVisibleNormal m, 1), TEST_OUT[2i+1] = 0
//   u_mode 3: TEST_OUT[2i] = (ggxVisibleNormalPdf(wo, m), ggxD(m), ggxG1(wo), 0),
//             m = TEST_IN[i].xyz
#include "lib/dispatch.glsl"
#include "lib/rng.glsl"
#include "lib/gltf_brdf.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_IN) readonly buffer In { vec4 inputs[]; };
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Out { vec4 outputs[]; };

uniform uint u_count;
uniform uint u_mode;
uniform uint u_seed;
uniform vec4 u_wo;
uniform vec4 u_base;
uniform vec4 u_layer;
uniform float u_alpha;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    Brdf b;
    b.baseColor = u_base.rgb;
    b.metallic = u_base.w;
    b.alpha = u_alpha;
    b.f0 = u_layer.rgb;
    b.specular = u_layer.w;
    vec3 wo = u_wo.xyz;
    Rng rng = rngCreate(u_seed, 0u, i, 5u);
    if (u_mode == 0u) {
        BrdfSample s = brdfSample(b, wo, vec3(rngNext(rng), rngNext2(rng)));
        outputs[2u * i] = vec4(s.wi, s.valid ? 1.0 : 0.0);
        outputs[2u * i + 1u] = vec4(s.weight, s.pdf);
    } else if (u_mode == 1u) {
        vec3 wi = inputs[i].xyz;
        outputs[2u * i] = vec4(brdfEval(b, wo, wi), brdfPdf(b, wo, wi));
        outputs[2u * i + 1u] = vec4(brdfEval(b, wi, wo), brdfPdf(b, wi, wo));
    } else if (u_mode == 2u) {
        outputs[2u * i] = vec4(sampleGgxVisibleNormal(wo, b.alpha, rngNext2(rng)), 1.0);
        outputs[2u * i + 1u] = vec4(0.0);
    } else {
        vec3 m = inputs[i].xyz;
        outputs[2u * i] = vec4(ggxVisibleNormalPdf(wo, m, b.alpha), ggxD(m, b.alpha), ggxG1(wo, b.alpha), 0.0);
        outputs[2u * i + 1u] = vec4(0.0);
    }
}
