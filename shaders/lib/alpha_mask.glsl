// glTF alphaMode as the traversal's hit filter: a triangle of a MASK material is there
// where alpha = baseColorFactor.a x the baseColor texture's alpha is at least
// alphaCutoff, one of a BLEND material with probability alpha (stochastic
// transparency, Enderton et al. 2010). Camera, shadow and photon rays all trace
// through render/intersect.comp or render/shadow.comp, which include this before the
// traversal, so every ray honours the same cut-outs.
//
// Variant define: HAS_ALPHA_MASK (0/1): without it the traversal tests nothing more.
#ifndef PF_LIB_ALPHA_MASK_GLSL
#define PF_LIB_ALPHA_MASK_GLSL

#include "lib/alpha.glsl"
#include "lib/rng.glsl"

// Whether the ray (origin, direction) meets triangle `triangle` at (b1, b2). BLEND's
// coin is a hash of the ray and the triangle: rays that differ (every pass jitters
// the camera rays, so every later ray differs too) toss independent coins, and a ray
// asked twice about one triangle (the closest and any-hit queries) gets one answer.
bool alphaMaskPasses(uint triangle, float b1, float b2, vec3 origin, vec3 direction) {
    uvec4 corners = shadingAt(triangle).meta;
    GpuMaterial m = materialAt(SHADING_MATERIAL(corners));
    uint mode = m.meta.y & (MATERIAL_FLAG_ALPHA_MASK | MATERIAL_FLAG_ALPHA_BLEND);
    if (mode == 0u) return true;
    float alpha = alphaAt(corners, m, b1, b2);
    if (mode == MATERIAL_FLAG_ALPHA_MASK) return alpha >= m.emission.w;
    uvec3 o = floatBitsToUint(origin), d = floatBitsToUint(direction);
    uint h = pcgHash(triangle ^ pcgHash(o.x ^ pcgHash(o.y ^ pcgHash(o.z ^ pcgHash(d.x ^ pcgHash(d.y ^ pcgHash(d.z)))))));
    return float(h >> 8u) * (1.0 / 16777216.0) < alpha;
}

// The traversal's hook (lib/bvh_traverse.glsl), where origin and direction are in scope.
#define BVH_HIT_FILTER(i, th) alphaMaskPasses(i, th.b1, th.b2, origin, direction)

#endif
