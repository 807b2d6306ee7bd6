// What a ray hit: position, normals, texture coordinates and the material's
// parameters there. Reads the scene's shading, material and texture buffers.
//
// Variant defines: HAS_TEXTURES (0/1) compiles the texture fetch only for scenes that
// have textures, HAS_NORMAL_MAP (0/1) the normal-texture perturbation of the shading
// normal only for scenes with a normal texture.
#ifndef PF_LIB_SURFACE_GLSL
#define PF_LIB_SURFACE_GLSL

#include "shared/types.h"
#include "shared/bindings.h"
#include "lib/bvh_traverse.glsl"
#include "lib/scene_shading_buffers.glsl"
#include "lib/octahedral.glsl"
#include "lib/ray_offset.glsl"
#include "lib/material_textures.glsl"

#ifndef HAS_NORMAL_MAP
#define HAS_NORMAL_MAP 1
#endif

struct Surface {
    vec3 position;
    vec3 geometricNormal;  // unit, on the side the ray came from
    vec3 shadingNormal;    // unit, same side as geometricNormal
    bool frontFace;        // the ray hit the side the winding calls front
    vec4 texCoords;        // uv sets 0 (xy) and 1 (zw): withSecondUvSet
    uint material;
    float area;            // of the hit triangle
    float offsetScale;     // for offsetRayOrigin: the triangle's largest coordinate
};

vec3 baseColorAt(Surface s) {
    GpuMaterial m = materialAt(s.material);
    vec3 c = m.baseColor.rgb;
#if HAS_TEXTURES
    if (m.meta.x != NO_TEXTURE) c *= sampleTexture(m.meta.x, s.texCoords).rgb;
#endif
    return c;
}

// The emitted radiance at the hit: emissiveFactor x strength times the emissive texture.
vec3 emissionAt(Surface s, GpuMaterial m) {
    vec3 e = m.emission.rgb;
#if HAS_TEXTURES
    uint tex = MATERIAL_EMISSIVE_TEXTURE(m.meta);
    if (tex != NO_TEXTURE && any(greaterThan(e, vec3(0.0)))) e *= sampleTexture(tex, s.texCoords).rgb;
#endif
    return e;
}

// The material at the hit: its factors times the textures there (metallicRoughness;
// transmission, specular and specularColor, KHR_materials_transmission / _specular).
GpuMaterial materialAt(Surface s) {
    GpuMaterial m = materialAt(s.material);
#if HAS_TEXTURES
    if (m.meta.z != NO_TEXTURE) {
        vec4 mr = sampleTexture(m.meta.z, s.texCoords);
        m.lobes.x *= mr.b;
        m.lobes.w *= mr.g;
    }
    if (m.textures.x != NO_TEXTURE) m.lobes.y *= sampleTexture(m.textures.x, s.texCoords).r;
    if (m.textures.y != NO_TEXTURE) m.layer.w *= sampleTexture(m.textures.y, s.texCoords).a;
    if (m.textures.z != NO_TEXTURE) m.layer.rgb *= sampleTexture(m.textures.z, s.texCoords).rgb;
#endif
    return m;
}

#if HAS_TEXTURES && HAS_NORMAL_MAP
// The normal texture's normal at the hit (glTF): n = T x + B y + N z, (x, y, z) the
// texel mapped to [-1, 1] with x, y times the texture's scale, T the interpolated
// vertex tangent (octahedral in GpuVertex, scene_packing.cpp) made orthogonal to the
// interpolated normal N, B = w cross(N, T) with w from the corners' handedness bits.
vec3 normalMapped(uvec4 corners, GpuVertex c0, GpuVertex c1, GpuVertex c2, float b0, float b1, float b2, vec3 n,
                  vec4 texCoords, GpuMaterial m) {
    vec3 t = b0 * octahedralDecode(c0.tangent) + b1 * octahedralDecode(c1.tangent) + b2 * octahedralDecode(c2.tangent);
    t -= n * dot(n, t);
    float tLen = length(t);
    if (!(tLen > 1e-8)) return n;
    t /= tLen;
    // A triangle's vertices share a handedness but across a seam; the majority decides.
    float w = bitCount(SHADING_HANDEDNESS(corners)) >= 2 ? -1.0 : 1.0;
    vec3 b = w * cross(n, t);
    vec3 tn = sampleTexture(m.meta.w, texCoords).xyz * 2.0 - 1.0;
    tn.xy *= m.baseColor.a;
    vec3 p = tn.x * t + tn.y * b + tn.z * n;
    float pLen = length(p);
    return pLen > 1e-8 ? p / pLen : n;
}
#endif

Surface surfaceAt(GpuHit hit, vec3 rayDirection) {
    GpuTriangle tri = triangleAt(hit.triangle);
    uvec4 corners = shadingAt(hit.triangle).meta;
    GpuVertex c0 = vertexAt(corners.x), c1 = vertexAt(corners.y), c2 = vertexAt(corners.z);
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
    vec3 ns = b0 * octahedralDecode(c0.normal) + hit.b1 * octahedralDecode(c1.normal) +
              hit.b2 * octahedralDecode(c2.normal);
    float nsLen = length(ns);
    ns = nsLen > 1e-8 ? ns / nsLen : s.geometricNormal;
    // The interpolated normal's side decides the flip, before any normal map tilts it.
    float side = dot(ns, s.geometricNormal) < 0.0 ? -1.0 : 1.0;
    s.material = SHADING_MATERIAL(corners);
    GpuMaterial m = materialAt(s.material);
    s.texCoords = withSecondUvSet(b0 * c0.uv + hit.b1 * c1.uv + hit.b2 * c2.uv, corners, m, hit.b1, hit.b2);
#if HAS_TEXTURES && HAS_NORMAL_MAP
    if (m.meta.w != NO_TEXTURE) ns = normalMapped(corners, c0, c1, c2, b0, hit.b1, hit.b2, ns, s.texCoords, m);
#endif
    s.shadingNormal = side * ns;
    return s;
}

#endif
