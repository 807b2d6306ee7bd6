// The opaque part of glTF 2.0's metallic-roughness BRDF (the specification's
// Appendix B, with KHR_materials_ior and KHR_materials_specular), in the shading
// frame (z = normal, both directions pointing away from the surface):
//   f = mix(dielectric, metal, metallic)
//   metal      = GGX(alpha) * (baseColor + (1 - baseColor)(1 - |VdotH|)^5)
//   dielectric = (1 - specular max(Fr)) baseColor / pi + specular Fr GGX(alpha),
//                Fr = F0 + (1 - F0)(1 - |VdotH|)^5
//   GGX(alpha) = D(h) G2(wo, wi) / (4 wo.z wi.z), height-correlated Smith G2.
// Single scattering only: no multiple-scattering compensation (Kulla & Conty 2017),
// so a rough conductor loses energy (docs/materials.md gives the amounts; the white
// furnace test in tests/gpu/render/brdf_test.cpp measures them).
// Sampling: the GGX lobe by its visible normals (lib/microfacet.glsl) with
// probability brdfSpecularProbability(wo), else cosine-weighted; brdfPdf is the
// mixture's density, so sample weights are f cos / pdf exactly.
#ifndef PF_LIB_GLTF_BRDF_GLSL
#define PF_LIB_GLTF_BRDF_GLSL

#include "lib/microfacet.glsl"
#include "lib/sampling.glsl"

struct Brdf {
    vec3 baseColor;
    float metallic;   // weight of the conductor in the opaque mix
    float alpha;      // GGX alpha = roughness^2
    vec3 f0;          // dielectric layer F0 (x specularColor)
    float specular;   // dielectric layer weight; 0: Lambertian dielectric
};

float brdfMax(vec3 v) { return max(v.x, max(v.y, v.z)); }

vec3 brdfEval(Brdf b, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0 || wi.z <= 0.0) return vec3(0.0);
    vec3 h = normalize(wo + wi);
    float vDotH = dot(wo, h);
    float ggx = ggxD(h, b.alpha) * ggxG2(wo, wi, b.alpha) / (4.0 * wo.z * wi.z);
    vec3 metal = ggx * schlickFresnel(b.baseColor, vDotH);
    vec3 fr = schlickFresnel(b.f0, vDotH);
    vec3 dielectric = (1.0 - b.specular * brdfMax(fr)) * b.baseColor * INV_PI + b.specular * fr * ggx;
    return mix(dielectric, metal, b.metallic);
}

// Probability of sampling the GGX lobe rather than the cosine lobe, from the lobes'
// rough share of the reflected energy at wo (only a choice: any value in (0, 1)
// leaves the estimate unbiased).
float brdfSpecularProbability(Brdf b, vec3 wo) {
    float spec = b.specular * brdfMax(schlickFresnel(b.f0, wo.z));
    float diffuse = (1.0 - spec) * dot(b.baseColor, vec3(0.2126, 0.7152, 0.0722));
    float dielectric = b.specular > 0.0 ? clamp(spec / max(1e-6, spec + diffuse), 0.1, 0.9) : 0.0;
    return mix(dielectric, 1.0, b.metallic);
}

float brdfPdf(Brdf b, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0 || wi.z <= 0.0) return 0.0;
    float ps = brdfSpecularProbability(b, wo);
    return ps * ggxReflectionPdf(wo, wi, b.alpha) + (1.0 - ps) * wi.z * INV_PI;
}

struct BrdfSample {
    vec3 wi;
    vec3 weight;  // f cos / pdf
    float pdf;    // solid angle
    bool valid;
};

BrdfSample brdfSample(Brdf b, vec3 wo, vec3 u) {
    BrdfSample s;
    s.valid = false;
    s.weight = vec3(0.0);
    s.pdf = 0.0;
    s.wi = vec3(0.0, 0.0, 1.0);
    if (wo.z <= 0.0) return s;
    if (u.x < brdfSpecularProbability(b, wo)) {
        vec3 m = sampleGgxVisibleNormal(wo, b.alpha, u.yz);
        s.wi = 2.0 * dot(wo, m) * m - wo;
    } else {
        s.wi = sampleCosineHemisphere(vec3(0.0, 0.0, 1.0), u.yz);
    }
    if (s.wi.z <= 0.0) return s;
    s.pdf = brdfPdf(b, wo, s.wi);
    if (!(s.pdf > 0.0)) return s;
    s.weight = brdfEval(b, wo, s.wi) * s.wi.z / s.pdf;
    s.valid = true;
    return s;
}

// The shading frame of unit n.
struct ShadingFrame {
    vec3 t, b, n;
};

ShadingFrame shadingFrame(vec3 n) {
    ShadingFrame f;
    f.n = n;
    orthonormalBasis(n, f.t, f.b);
    return f;
}

vec3 toLocal(ShadingFrame f, vec3 v) { return vec3(dot(v, f.t), dot(v, f.b), dot(v, f.n)); }
vec3 toWorld(ShadingFrame f, vec3 v) { return v.x * f.t + v.y * f.b + v.z * f.n; }

#endif
