// What a ray hit: position, normals, texture coordinates and the material's
// parameters there. Reads the scene's shading, material and texture buffers.
//
// Variant defines: HAS_TEXTURES (0/1) compiles the texture fetch only for scenes that
// have textures.
#ifndef PF_LIB_SURFACE_GLSL
#define PF_LIB_SURFACE_GLSL

#include "shared/types.h"
#include "shared/bindings.h"
#include "lib/bvh_traverse.glsl"
#include "lib/ray_offset.glsl"

#ifndef HAS_TEXTURES
#define HAS_TEXTURES 1
#endif

layout(std430, binding = BINDING_SHADING) readonly buffer Shading { GpuTriangleShading shading[]; };
layout(std430, binding = BINDING_MATERIALS) readonly buffer Materials { GpuMaterial materials[]; };
#if HAS_TEXTURES
layout(std430, binding = BINDING_TEXTURES) readonly buffer Textures { GpuTexture textures[]; };
layout(std430, binding = BINDING_TEXELS) readonly buffer Texels { uvec2 texels[]; };
#endif

struct Surface {
    vec3 position;
    vec3 geometricNormal;  // unit, on the side the ray came from
    vec3 shadingNormal;    // unit, same side as geometricNormal
    bool frontFace;        // the ray hit the side the winding calls front
    vec2 uv;
    uint material;
    float area;            // of the hit triangle
    float offsetScale;     // for offsetRayOrigin: the triangle's largest coordinate
};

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
    uvec2 w = texels[t.info.x + uint(y) * t.info.y + uint(x)];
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

// Bilinear (or, for TEXTURE_NEAREST, nearest-texel) lookup in linear RGBA; uv (0,0) is
// the top-left texel's corner, as in glTF.
vec4 sampleTexture(uint index, vec2 uv) {
    GpuTexture t = textures[index];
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

vec3 baseColorAt(Surface s) {
    GpuMaterial m = materials[s.material];
    vec3 c = m.baseColor.rgb;
#if HAS_TEXTURES
    if (m.meta.x != NO_TEXTURE) c *= sampleTexture(m.meta.x, s.uv).rgb;
#endif
    return c;
}

// The material at the hit: its factors times the metallicRoughness texture there.
GpuMaterial materialAt(Surface s) {
    GpuMaterial m = materials[s.material];
#if HAS_TEXTURES
    if (m.meta.z != NO_TEXTURE) {
        vec4 mr = sampleTexture(m.meta.z, s.uv);
        m.lobes.x *= mr.b;
        m.lobes.w *= mr.g;
    }
#endif
    return m;
}

Surface surfaceAt(GpuHit hit, vec3 rayDirection) {
    GpuTriangle tri = triangles[hit.triangle];
    GpuTriangleShading sh = shading[hit.triangle];
    float b0 = 1.0 - hit.b1 - hit.b2;
    Surface s;
    // From barycentrics, not origin + t * direction: exact to the triangle's plane.
    s.position = b0 * tri.v0.xyz + hit.b1 * tri.v1.xyz + hit.b2 * tri.v2.xyz;
    vec3 c = cross(tri.v1.xyz - tri.v0.xyz, tri.v2.xyz - tri.v0.xyz);
    float len = length(c);
    s.area = 0.5 * len;
    s.offsetScale = rayOffsetScale(tri.v0.xyz, tri.v1.xyz, tri.v2.xyz);
    vec3 ng = len > 0.0 ? c / len : vec3(0.0, 0.0, 1.0);
    s.frontFace = dot(rayDirection, ng) < 0.0;
    s.geometricNormal = s.frontFace ? ng : -ng;
    vec3 ns = b0 * sh.n0.xyz + hit.b1 * sh.n1.xyz + hit.b2 * sh.n2.xyz;
    float nsLen = length(ns);
    ns = nsLen > 1e-8 ? ns / nsLen : s.geometricNormal;
    s.shadingNormal = dot(ns, s.geometricNormal) < 0.0 ? -ns : ns;
    s.uv = b0 * sh.uv01.xy + hit.b1 * sh.uv01.zw + hit.b2 * sh.uv2.xy;
    s.material = sh.meta.x;
    return s;
}

#endif
