// The specular part of a material at a hit, shared by eye paths (render/shade.comp)
// and photons (photons/photon_scatter.comp), so both see the same mirrors and glass:
// a material is a stochastic mix of lobes (GpuMaterial) — metal with probability
// `metallic`, else glass with probability `transmission`, else diffuse. For a
// mirror or glass lobe it returns the continued ray; glass picks reflection or
// refraction by its Fresnel reflectance (refracting solids bend, thin walls do not).
// Variant defines: HAS_MIRROR, HAS_GLASS (compile the lobe only when the scene has it).
#ifndef PF_LIB_SPECULAR_GLSL
#define PF_LIB_SPECULAR_GLSL

#include "lib/bsdf.glsl"
#include "lib/ray_offset.glsl"
#include "lib/rng.glsl"
#include "lib/surface.glsl"

#ifndef HAS_MIRROR
#define HAS_MIRROR 1
#endif
#ifndef HAS_GLASS
#define HAS_GLASS 1
#endif

struct SpecularBounce {
    bool specular;   // false: the diffuse lobe was chosen, nothing else is set
    vec3 origin;     // offset off the surface on the side the ray leaves to
    vec3 direction;
    vec3 weight;     // multiplies the path throughput (or photon power)
};

SpecularBounce scatterSpecular(Surface s, GpuMaterial m, vec3 d, vec3 baseColor, inout Rng rng) {
    SpecularBounce b;
    b.specular = false;
    float lobe = rngNext(rng);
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
        return b;
    }
#endif
    return b;
}

#endif
