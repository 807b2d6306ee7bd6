// The scene's per-triangle shading data, materials and textures, and the texture
// lookup (wrap modes, NEAREST or bilinear, KHR_texture_transform). Needs no BVH, so
// the traversal's alpha test (lib/alpha_mask.glsl) can read it too.
//
// Variant defines: HAS_TEXTURES (0/1) compiles the texture fetch only for scenes that
// have textures, HAS_SECOND_UV_SET (0/1) the second uv set's fetch only for scenes
// with a material whose textures read two.
#ifndef PF_LIB_MATERIAL_TEXTURES_GLSL
#define PF_LIB_MATERIAL_TEXTURES_GLSL

#include "shared/types.h"
#include "shared/bindings.h"

#ifndef HAS_TEXTURES
#define HAS_TEXTURES 1
#endif
#ifndef HAS_SECOND_UV_SET
#define HAS_SECOND_UV_SET 1
#endif

#include "lib/scene_shading_buffers.glsl"
#include "lib/octahedral.glsl"

// Buffer textures, as the per-triangle arrays (lib/scene_buffers.glsl says why): each
// hit reads its own material, texture records and texels.
layout(binding = TEXUNIT_MATERIALS) uniform usamplerBuffer materialTexels;  // 7 a material
GpuMaterial materialAt(uint i) {
    int k = int(7u * i);
    GpuMaterial m;
    m.baseColor = uintBitsToFloat(texelFetch(materialTexels, k + 0));
    m.emission = uintBitsToFloat(texelFetch(materialTexels, k + 1));
    m.lobes = uintBitsToFloat(texelFetch(materialTexels, k + 2));
    m.meta = texelFetch(materialTexels, k + 3);
    m.layer = uintBitsToFloat(texelFetch(materialTexels, k + 4));
    m.volume = uintBitsToFloat(texelFetch(materialTexels, k + 5));
    m.textures = texelFetch(materialTexels, k + 6);
    return m;
}
#if HAS_TEXTURES
layout(binding = TEXUNIT_TEXTURES) uniform usamplerBuffer textureTexels;  // 3 a texture
GpuTexture textureAt(uint i) {
    int k = int(3u * i);
    GpuTexture t;
    t.info = texelFetch(textureTexels, k + 0);
    t.uvRow0 = uintBitsToFloat(texelFetch(textureTexels, k + 1));
    t.uvRow1 = uintBitsToFloat(texelFetch(textureTexels, k + 2));
    return t;
}
// The texel pool, RG32UI: one texel of a texture (two packHalf2x16 words) a texel.
layout(binding = TEXUNIT_TEXELS) uniform usamplerBuffer texelPool;
#endif

// A point's texture coordinates, what sampleTexture reads: xy the material's first uv
// set (`uv`, interpolated at barycentrics (b1, b2) of the triangle whose shading record
// is `corners` and material `m`), zw its second — each corner's next GpuVertex record
// holds it (MATERIAL_FLAG_SECOND_UV_SET) — or the first again where it has none.
vec4 withSecondUvSet(vec2 uv, uvec4 corners, GpuMaterial m, float b1, float b2) {
    vec4 t = vec4(uv, uv);
#if HAS_TEXTURES && HAS_SECOND_UV_SET
    if ((m.meta.y & MATERIAL_FLAG_SECOND_UV_SET) != 0u)
        t.zw = (1.0 - b1 - b2) * vertexAt(corners.x + 1u).uv + b1 * vertexAt(corners.y + 1u).uv +
               b2 * vertexAt(corners.z + 1u).uv;
#endif
    return t;
}

// The texture coordinates at barycentrics (b1, b2) of the triangle whose shading record
// is `corners` and material `m`.
vec4 texCoordsAt(uvec4 corners, GpuMaterial m, float b1, float b2) {
    vec2 uv = (1.0 - b1 - b2) * vertexAt(corners.x).uv + b1 * vertexAt(corners.y).uv + b2 * vertexAt(corners.z).uv;
    return withSecondUvSet(uv, corners, m, b1, b2);
}

#if HAS_TEXTURES
float wrapCoordinate(float x, uint mode) {
    if (mode == WRAP_CLAMP) return clamp(x, 0.0, 1.0);
    if (mode == WRAP_MIRROR) {
        float m = mod(x, 2.0);
        return m > 1.0 ? 2.0 - m : m;
    }
    return x - floor(x);
}

vec4 texel(GpuTexture t, int x, int y) {
    uvec2 w = texelFetch(texelPool, int(t.info.x + uint(y) * t.info.y + uint(x))).xy;
    return vec4(unpackHalf2x16(w.x), unpackHalf2x16(w.y));
}

int wrapIndex(int i, int size, uint mode) {
    if (mode == WRAP_CLAMP) return clamp(i, 0, size - 1);
    if (mode == WRAP_MIRROR) {
        int period = 2 * size;
        int m = ((i % period) + period) % period;
        return m < size ? m : period - 1 - m;
    }
    return ((i % size) + size) % size;
}

// Bilinear (or, for TEXTURE_NEAREST, nearest-texel) lookup in linear RGBA at the uv set
// the texture reads of `texCoords` (withSecondUvSet); uv (0,0) is the top-left texel's
// corner, as in glTF.
vec4 sampleTexture(uint index, vec4 texCoords) {
    GpuTexture t = textureAt(index);
    vec2 uv = (t.info.w & TEXTURE_SECOND_UV_SET) != 0u ? texCoords.zw : texCoords.xy;
    uv = vec2(dot(t.uvRow0.xy, uv) + t.uvRow0.z, dot(t.uvRow1.xy, uv) + t.uvRow1.z);
    int w = int(t.info.y), h = int(t.info.z);
    uint wrapS = t.info.w & 0xffu, wrapT = (t.info.w >> 8u) & 0xffu;
    vec2 q = vec2(wrapCoordinate(uv.x, wrapS) * float(w), wrapCoordinate(uv.y, wrapT) * float(h));
    if ((t.info.w & TEXTURE_NEAREST) != 0u)
        return texel(t, wrapIndex(int(floor(q.x)), w, wrapS), wrapIndex(int(floor(q.y)), h, wrapT));
    vec2 p = q - 0.5;
    ivec2 i0 = ivec2(floor(p));
    vec2 f = p - vec2(i0);
    int x0 = wrapIndex(i0.x, w, wrapS), x1 = wrapIndex(i0.x + 1, w, wrapS);
    int y0 = wrapIndex(i0.y, h, wrapT), y1 = wrapIndex(i0.y + 1, h, wrapT);
    return mix(mix(texel(t, x0, y0), texel(t, x1, y0), f.x),
               mix(texel(t, x0, y1), texel(t, x1, y1), f.x), f.y);
}
#endif

#endif
