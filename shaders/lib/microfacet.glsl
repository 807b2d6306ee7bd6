// The GGX / Trowbridge-Reitz microfacet distribution (Walter et al. 2007) in the
// shading frame (z = normal), isotropic, with Smith's height-correlated masking-
// shadowing (Heitz 2014) and sampling of the visible normals (Heitz 2018, "Sampling
// the GGX Distribution of Visible Normals", JCGT 7(4)). alpha = roughness^2 (glTF).
// Each sampling routine's pdf is here too; tests/gpu/render/brdf_test.cpp holds them
// to each other by chi-square tests.
#ifndef PF_LIB_MICROFACET_GLSL
#define PF_LIB_MICROFACET_GLSL

#include "lib/sampling.glsl"

// Normal distribution D(m), m a unit microfacet normal with m.z = cos(theta_m).
float ggxD(vec3 m, float alpha) {
    if (m.z <= 0.0) return 0.0;
    float a2 = alpha * alpha;
    float t = m.z * m.z * (a2 - 1.0) + 1.0;
    return a2 / (PI * t * t);
}

// Smith's Lambda for direction w (unit).
float ggxLambda(vec3 w, float alpha) {
    float z2 = w.z * w.z;
    if (z2 <= 0.0) return 1e30;
    float tan2 = max(0.0, 1.0 - z2) / z2;
    return 0.5 * (sqrt(1.0 + alpha * alpha * tan2) - 1.0);
}

float ggxG1(vec3 w, float alpha) { return 1.0 / (1.0 + ggxLambda(w, alpha)); }

// Height-correlated masking-shadowing of the pair (Heitz 2014, eq. 99).
float ggxG2(vec3 wo, vec3 wi, float alpha) {
    return 1.0 / (1.0 + ggxLambda(wo, alpha) + ggxLambda(wi, alpha));
}

// A microfacet normal distributed as the normals visible from wo (wo.z > 0):
// pdf D_wo(m) = G1(wo) max(0, wo.m) D(m) / wo.z  (Heitz 2018, listing 1).
vec3 sampleGgxVisibleNormal(vec3 wo, float alpha, vec2 u) {
    vec3 vh = normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
    float lensq = vh.x * vh.x + vh.y * vh.y;
    vec3 t1 = lensq > 0.0 ? vec3(-vh.y, vh.x, 0.0) * inversesqrt(lensq) : vec3(1.0, 0.0, 0.0);
    vec3 t2 = cross(vh, t1);
    float r = sqrt(u.x);
    float phi = 2.0 * PI * u.y;
    float p1 = r * cos(phi);
    float p2 = r * sin(phi);
    float s = 0.5 * (1.0 + vh.z);
    p2 = (1.0 - s) * sqrt(max(0.0, 1.0 - p1 * p1)) + s * p2;
    vec3 nh = p1 * t1 + p2 * t2 + sqrt(max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
    return normalize(vec3(alpha * nh.x, alpha * nh.y, max(1e-7, nh.z)));
}

float ggxVisibleNormalPdf(vec3 wo, vec3 m, float alpha) {
    if (wo.z <= 0.0) return 0.0;
    return ggxG1(wo, alpha) * max(0.0, dot(wo, m)) * ggxD(m, alpha) / wo.z;
}

// Solid-angle pdf of wi = reflect(-wo, m) with m ~ D_wo: D_wo(m) / (4 wo.m).
float ggxReflectionPdf(vec3 wo, vec3 wi, float alpha) {
    if (wo.z <= 0.0 || wi.z <= 0.0) return 0.0;
    vec3 m = normalize(wo + wi);
    return ggxG1(wo, alpha) * ggxD(m, alpha) / (4.0 * wo.z);
}

// Schlick's Fresnel with f90 = 1.
vec3 schlickFresnel(vec3 f0, float cosTheta) {
    float w = 1.0 - clamp(cosTheta, 0.0, 1.0);
    float w2 = w * w;
    return f0 + (vec3(1.0) - f0) * (w2 * w2 * w);
}

#endif
