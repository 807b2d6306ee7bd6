// Rough glass: the GGX microfacet dielectric of Walter et al. 2007 ("Microfacet
// Models for Refraction through Rough Surfaces"), for KHR_materials_transmission with
// roughness >= MATERIAL_SMOOTH_ROUGHNESS. In the shading frame oriented to wo's side
// (wo.z > 0, both directions pointing away from the surface); eta = n(wo's side) /
// n(the other side), as fresnelDielectric takes it.
//   reflection   f = F D G2 / (4 |wo.z| |wi.z|),                 h = normalize(wo + wi)
//   transmission f = |wi.h| |wo.h| (1 - F) D G2 / (|wo.z| |wi.z| (eta wo.h + wi.h)^2),
//                h = normalize(-(eta wo + wi)) on wo's side,
// F the exact dielectric Fresnel at wo.h. The transmission term leaves out the
// (n_t/n_i)^2 radiance scaling, as the smooth glass does (lib/specular.glsl): a path
// that enters a solid leaves it again and the factors cancel, and photons carry power,
// which the scaling does not apply to.
// Sampling: h from the normals visible from wo (Heitz 2018), then reflection with
// probability F(wo.h), else refraction; the weight f |wi.z| / pdf is G2 / G1(wo)
// either way, so a sample never carries more than it should and the mean weight is
// the directional albedo (below 1 only by what single scattering loses).
#ifndef PF_LIB_ROUGH_DIELECTRIC_GLSL
#define PF_LIB_ROUGH_DIELECTRIC_GLSL

#include "lib/bsdf.glsl"
#include "lib/microfacet.glsl"

// The half vector of a refraction pair, on wo's side; vec3(0) when there is none.
vec3 refractionHalfVector(vec3 wo, vec3 wi, float eta) {
    vec3 h = -(eta * wo + wi);
    float len = length(h);
    if (!(len > 1e-9)) return vec3(0.0);
    h /= len;
    return h.z < 0.0 ? -h : h;
}

float roughDielectricEval(vec3 wo, vec3 wi, float eta, float alpha) {
    if (wo.z <= 0.0 || wi.z == 0.0) return 0.0;
    float cosT;
    if (wi.z > 0.0) {
        vec3 h = normalize(wo + wi);
        float F = fresnelDielectric(dot(wo, h), eta, cosT);
        return F * ggxD(h, alpha) * ggxG2(wo, wi, alpha) / (4.0 * wo.z * wi.z);
    }
    vec3 h = refractionHalfVector(wo, wi, eta);
    float oh = dot(wo, h), ih = dot(wi, h);
    if (!(oh > 0.0) || !(ih < 0.0)) return 0.0;
    float F = fresnelDielectric(oh, eta, cosT);
    float denom = eta * oh + ih;
    return abs(ih) * oh * (1.0 - F) * ggxD(h, alpha) * ggxG2(wo, wi, alpha) /
           (wo.z * abs(wi.z) * denom * denom);
}

// Solid-angle density of roughDielectricSample's wi.
float roughDielectricPdf(vec3 wo, vec3 wi, float eta, float alpha) {
    if (wo.z <= 0.0 || wi.z == 0.0) return 0.0;
    float cosT;
    if (wi.z > 0.0) {
        vec3 h = normalize(wo + wi);
        float oh = dot(wo, h);
        if (!(oh > 0.0)) return 0.0;
        return fresnelDielectric(oh, eta, cosT) * ggxVisibleNormalPdf(wo, h, alpha) / (4.0 * oh);
    }
    vec3 h = refractionHalfVector(wo, wi, eta);
    float oh = dot(wo, h), ih = dot(wi, h);
    if (!(oh > 0.0) || !(ih < 0.0)) return 0.0;
    float F = fresnelDielectric(oh, eta, cosT);
    float denom = eta * oh + ih;
    return (1.0 - F) * ggxVisibleNormalPdf(wo, h, alpha) * abs(ih) / (denom * denom);
}

struct RoughDielectricSample {
    vec3 wi;
    float weight;   // f |wi.z| / pdf = G2 / G1(wo)
    float pdf;
    bool reflected;
    bool valid;     // false: the sample left the surface on the wrong side (weight 0)
};

// What a sampler returns before it has a direction: invalid, weight 0.
RoughDielectricSample noRoughSample() {
    return RoughDielectricSample(vec3(0.0, 0.0, 1.0), 0.0, 0.0, false, false);
}

// The samplers' first step: a visible microfacet normal h for wo (u.yz) and wo.h;
// false where wo is below the surface or h does not face it.
bool visibleFacet(vec3 wo, float alpha, vec3 u, out vec3 h, out float oh) {
    h = vec3(0.0, 0.0, 1.0);
    oh = 0.0;
    if (wo.z <= 0.0) return false;
    h = sampleGgxVisibleNormal(wo, alpha, u.yz);
    oh = dot(wo, h);
    return oh > 0.0;
}

RoughDielectricSample roughDielectricSample(vec3 wo, float eta, float alpha, vec3 u) {
    RoughDielectricSample s = noRoughSample();
    vec3 h;
    float oh;
    if (!visibleFacet(wo, alpha, u, h, oh)) return s;
    float cosT;
    float F = fresnelDielectric(oh, eta, cosT);
    s.reflected = u.x < F;
    if (s.reflected) {
        s.wi = 2.0 * oh * h - wo;
        if (s.wi.z <= 0.0) return s;
    } else {
        s.wi = refractDirection(-wo, h, eta, oh, cosT);
        if (s.wi.z >= 0.0) return s;
    }
    s.pdf = roughDielectricPdf(wo, s.wi, eta, alpha);
    if (!(s.pdf > 0.0)) return s;
    s.weight = ggxG2(wo, s.wi, alpha) / ggxG1(wo, alpha);
    s.valid = true;
    return s;
}

// The thin wall's f and the density of roughThinWallSample's wi: the reflection's, on
// the far side at the mirrored direction, weighted by F or 1 - F at the half vector.
// thinWallSide gives that weight (0 where wi has no reflection pair), r and h.
float thinWallSide(vec3 wo, vec3 wi, float eta, out vec3 r, out vec3 h) {
    r = vec3(wi.xy, abs(wi.z));
    h = vec3(0.0, 0.0, 1.0);
    if (wo.z <= 0.0 || r.z <= 0.0) return 0.0;
    h = normalize(wo + r);
    float cosT;
    float F = fresnelDielectric(dot(wo, h), eta, cosT);
    return wi.z > 0.0 ? F : 1.0 - F;
}

float roughThinWallEval(vec3 wo, vec3 wi, float eta, float alpha) {
    vec3 r, h;
    float side = thinWallSide(wo, wi, eta, r, h);
    return side > 0.0 ? side * ggxD(h, alpha) * ggxG2(wo, r, alpha) / (4.0 * wo.z * r.z) : 0.0;
}

float roughThinWallPdf(vec3 wo, vec3 wi, float eta, float alpha) {
    vec3 r, h;
    float side = thinWallSide(wo, wi, eta, r, h);
    return side > 0.0 ? side * ggxReflectionPdf(wo, r, alpha) : 0.0;
}

// A rough thin wall (glTF's thin-walled transmission with roughness, no volume): the
// GGX reflection r about a visible normal h, kept with probability F(wo.h) (one
// interface, as the smooth thin wall), else mirrored through the wall's plane, (r.x,
// r.y, -r.z): the specification's thin BTDF is the BRDF with the far side's direction
// flipped, so light keeps its direction on average and spreads as the reflection does
// (a smooth wall lets it through unbent). The weight is G2(wo, r) / G1(wo) either way.
RoughDielectricSample roughThinWallSample(vec3 wo, float eta, float alpha, vec3 u) {
    RoughDielectricSample s = noRoughSample();
    vec3 h;
    float oh;
    if (!visibleFacet(wo, alpha, u, h, oh)) return s;
    vec3 r = 2.0 * oh * h - wo;
    if (r.z <= 0.0) return s;
    float cosT;
    float F = fresnelDielectric(oh, eta, cosT);
    s.reflected = u.x < F;
    s.wi = s.reflected ? r : vec3(r.xy, -r.z);
    s.pdf = ggxReflectionPdf(wo, r, alpha) * (s.reflected ? F : 1.0 - F);
    if (!(s.pdf > 0.0)) return s;
    s.weight = ggxG2(wo, r, alpha) / ggxG1(wo, alpha);
    s.valid = true;
    return s;
}

#endif
