// A surface's glTF alpha: alpha = baseColorFactor.a x the baseColor texture's alpha.
// MASK keeps the surface where alpha >= alphaCutoff, BLEND keeps it with probability
// alpha (lib/alpha_mask.glsl tests rays against it); alphaCoverage is what a light
// sample or an emitted photon on an emitter carries: the expected presence, 1 or 0
// for MASK, alpha for BLEND, 1 for OPAQUE.
#ifndef PF_LIB_ALPHA_GLSL
#define PF_LIB_ALPHA_GLSL

#include "lib/material_textures.glsl"

// The alpha of material `m` at barycentrics (b1, b2) of the triangle whose shading
// record is `corners`.
float alphaAt(uvec4 corners, GpuMaterial m, float b1, float b2) {
    float alpha = m.volume.w;
#if HAS_TEXTURES
    if (m.meta.x != NO_TEXTURE) {
        alpha *= sampleTexture(m.meta.x, texCoordsAt(corners, m, b1, b2)).a;
    }
#endif
    return alpha;
}

float alphaCoverage(uvec4 corners, GpuMaterial m, float b1, float b2) {
    uint mode = m.meta.y & (MATERIAL_FLAG_ALPHA_MASK | MATERIAL_FLAG_ALPHA_BLEND);
    if (mode == 0u) return 1.0;
    float alpha = alphaAt(corners, m, b1, b2);
    if (mode == MATERIAL_FLAG_ALPHA_MASK) return alpha >= m.emission.w ? 1.0 : 0.0;
    return clamp(alpha, 0.0, 1.0);
}

#endif
