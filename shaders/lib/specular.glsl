// The specular part of a material at a hit, shared by eye paths (render/shade.comp)
// and photons (photons/photon_scatter.comp), so both see the same mirrors and glass:
// a material is a stochastic mix of lobes (GpuMaterial) — metal with probability
// `metallic`, else glass with probability `transmission`, else diffuse. For a
// mirror or glass lobe it returns the continued ray; glass picks reflection or
// refraction by its Fresnel reflectance (refracting solids bend, thin walls do not).
// With HAS_MICROFACET, a material of roughness >= MATERIAL_SMOOTH_ROUGHNESS returns
// its opaque part as the GGX BRDF (glossy: lib/gltf_brdf.glsl), and a smooth
// dielectric layer reflects as a mirror with its Schlick reflectance.
// Variant defines: HAS_MIRROR, HAS_GLASS, HAS_MICROFACET (compile the lobe only when
// the scene has it).
#ifndef PF_LIB_SPECULAR_GLSL
#define PF_LIB_SPECULAR_GLSL

#include "lib/bsdf.glsl"
#include "lib/ray_offset.glsl"
#include "lib/rng.glsl"
#include "lib/surface.glsl"
// Included once at its first #include, even inside a disabled #if: so what the
// HAS_MICROFACET block below includes and other code needs comes first.
#include "lib/sampling.glsl"

#ifndef HAS_MIRROR
#define HAS_MIRROR 1
#endif
#ifndef HAS_GLASS
#define HAS_GLASS 1
#endif

#ifndef HAS_MICROFACET
#define HAS_MICROFACET 1
#endif
#if HAS_MICROFACET
#include "lib/gltf_brdf.glsl"
#include "lib/rough_dielectric.glsl"
#endif

struct SpecularBounce {
    bool specular;   // false: a non-delta lobe was chosen, only `glossy` (and brdf) set
    bool glossy;     // !specular: the GGX BRDF `brdf` (HAS_MICROFACET), else Lambertian
    vec3 origin;     // offset off the surface on the side the ray leaves to
    vec3 direction;
    vec3 weight;     // multiplies the path throughput (or photon power)
#if HAS_MICROFACET
    Brdf brdf;
#endif
};

#if HAS_MICROFACET
bool materialRough(GpuMaterial m) { return m.lobes.w >= MATERIAL_SMOOTH_ROUGHNESS; }

// The opaque BRDF of a rough material: the conductor's weight among the opaque lobes.
Brdf materialBrdf(GpuMaterial m, vec3 baseColor) {
    Brdf b;
    float dielectric = (1.0 - m.lobes.x) * (1.0 - m.lobes.y);
    b.baseColor = baseColor;
    b.metallic = m.lobes.x / max(1e-8, m.lobes.x + dielectric);
    b.alpha = m.lobes.w * m.lobes.w;
    b.f0 = m.layer.rgb;
    b.specular = m.layer.w;
    return b;
}
#endif

#ifndef HAS_VOLUME
#define HAS_VOLUME 1
#endif

// Beer-Lambert transmittance of the segment a ray ran inside a solid glass before
// reaching its back face at distance t (KHR_materials_volume). One medium at a time:
// a segment inside the glass that ends on another object is not attenuated.
vec3 volumeTransmittance(Surface s, GpuMaterial m, float t) {
#if HAS_VOLUME
    bool solid = (m.meta.y & MATERIAL_FLAG_THIN_WALLED) == 0u && m.lobes.y > 0.0;
    if (solid && !s.frontFace) return exp(-m.volume.rgb * t);
#endif
    return vec3(1.0);
}

// Whether the material has a non-delta part, where photons are stored (whatever lobe
// the photon then takes, so that the stored density is the whole incident flux).
// Nothing but the Lambertian base: no mirror, glass, rough or layered lobe. Only such a
// hit's photons connect to the camera, and only such an eye hit shares its caustic with
// those connections (lib/camera_connection.glsl), so both sides ask the same question.
bool materialLambertian(GpuMaterial m) {
#if HAS_MICROFACET
    if (materialRough(m)) return false;
#endif
    return m.lobes.x == 0.0 && m.lobes.y == 0.0 && m.layer.w == 0.0;
}

bool materialHasNonDelta(GpuMaterial m) {
#if HAS_MICROFACET
    if (materialRough(m)) return (1.0 - m.lobes.x) * m.lobes.y < 1.0;
#endif
    return (1.0 - m.lobes.x) * (1.0 - m.lobes.y) > 0.0;
}

#if HAS_GLASS
void glassBounce(Surface s, GpuMaterial m, vec3 d, vec3 baseColor, inout Rng rng, inout SpecularBounce b) {
    b.specular = true;
    bool thin = (m.meta.y & MATERIAL_FLAG_THIN_WALLED) != 0u;
    // Entering the solid when the ray hits the front (outward) face.
    float eta = thin ? 1.0 / m.lobes.z : (s.frontFace ? 1.0 / m.lobes.z : m.lobes.z);
    vec3 n = s.shadingNormal;
    float cosI = -dot(d, n);
    if (cosI <= 0.0) {
        n = s.geometricNormal;
        cosI = -dot(d, n);
    }
#if HAS_MICROFACET
    // Rough glass: a solid's reflection or refraction (Walter et al. 2007), or a thin
    // wall's reflection or mirrored reflection, sampled by the visible microfacet
    // normals and followed like a specular bounce (it stores no photons and does not
    // end eye paths), with weight G2 / G1 (lib/rough_dielectric.glsl).
    if (materialRough(m)) {
        ShadingFrame frame = shadingFrame(n);
        vec3 u = vec3(rngNext(rng), rngNext2(rng));
        float alpha = m.lobes.w * m.lobes.w;
        RoughDielectricSample r = thin ? roughThinWallSample(toLocal(frame, -d), eta, alpha, u)
                                       : roughDielectricSample(toLocal(frame, -d), eta, alpha, u);
        vec3 wi = toWorld(frame, r.wi);
        float side = dot(wi, s.geometricNormal);
        b.direction = r.valid ? wi : d;
        b.origin = offsetRayOrigin(s.position, side > 0.0 ? s.geometricNormal : -s.geometricNormal, s.offsetScale);
        // Below the real surface for a reflection (above for a refraction): absorbed.
        bool through = r.valid && (r.reflected ? side > 0.0 : side < 0.0);
        b.weight = through ? (r.reflected ? vec3(r.weight) : baseColor * r.weight) : vec3(0.0);
        return;
    }
#endif
    float cosT;
    float reflectance = fresnelDielectric(cosI, eta, cosT);
    if (rngNext(rng) < reflectance) {
        b.direction = reflectDirection(d, n, s.geometricNormal);
        b.origin = offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale);
        b.weight = vec3(1.0);
    } else {
        vec3 t = thin ? d : refractDirection(d, n, eta, cosI, cosT);
        if (dot(t, s.geometricNormal) >= 0.0) t = d;  // shading normal tilted too far
        b.direction = t;
        b.origin = offsetRayOrigin(s.position, -s.geometricNormal, s.offsetScale);
        b.weight = baseColor;  // glTF: transmission is tinted by the base colour
    }
}
#endif

SpecularBounce scatterSpecular(Surface s, GpuMaterial m, vec3 d, vec3 baseColor, inout Rng rng) {
    SpecularBounce b;
    b.specular = false;
    b.glossy = false;
    float lobe = rngNext(rng);
#if HAS_MICROFACET
    if (materialRough(m)) {
        // Glass with probability (1 - metallic) transmission, else the opaque GGX BRDF.
#if HAS_GLASS
        if (lobe < (1.0 - m.lobes.x) * m.lobes.y) {
            glassBounce(s, m, d, baseColor, rng, b);
            return b;
        }
#endif
        b.glossy = true;
        b.brdf = materialBrdf(m, baseColor);
        return b;
    }
#endif
#if HAS_MIRROR
    if (lobe < m.lobes.x) {
        b.specular = true;
        b.direction = reflectDirection(d, s.shadingNormal, s.geometricNormal);
        b.origin = offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale);
        b.weight = baseColor;
        return b;
    }
#endif
#if HAS_GLASS
    float glassLobe = (lobe - m.lobes.x) / max(1e-8, 1.0 - m.lobes.x);
    if (glassLobe < m.lobes.y) {
        glassBounce(s, m, d, baseColor, rng, b);
        return b;
    }
#endif
#if HAS_MICROFACET && HAS_MIRROR
    // A smooth dielectric layer: a mirror of reflectance specular Fr(cos) over the
    // Lambertian base, which takes what the layer does not reflect.
    if (m.layer.w > 0.0) {
        vec3 fr = schlickFresnel(m.layer.rgb, abs(dot(d, s.shadingNormal)));
        float p = m.layer.w * brdfMax(fr);
        if (rngNext(rng) < p) {
            b.specular = true;
            b.direction = reflectDirection(d, s.shadingNormal, s.geometricNormal);
            b.origin = offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale);
            b.weight = fr / brdfMax(fr);
            return b;
        }
    }
#endif
    return b;
}

#endif
