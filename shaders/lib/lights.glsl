// Next-event estimation: pick one light by power from the light table (cdf in
// params.y) and sample a point or direction on it, as seen from a shading point.
#ifndef PF_LIB_LIGHTS_GLSL
#define PF_LIB_LIGHTS_GLSL

#include "shared/types.h"
#include "shared/bindings.h"
#include "lib/sampling.glsl"
#include "lib/ray_offset.glsl"
#include "lib/bvh_traverse.glsl"
#include "lib/frame.glsl"
#include "lib/material_textures.glsl"
#include "lib/environment_light.glsl"

// Variant define: HAS_EMISSIVE_TEXTURE (0/1) compiles the emissiveTexture lookup at
// sampled light points only for scenes with an emissive texture.
#ifndef HAS_EMISSIVE_TEXTURE
#define HAS_EMISSIVE_TEXTURE 1
#endif
// HAS_ALPHA_MASK (0/1): a sampled point of an alpha-tested emitter carries its
// coverage (lib/alpha.glsl), so cut-outs emit nothing and BLEND emits alpha of it.
#ifndef HAS_ALPHA_MASK
#define HAS_ALPHA_MASK 1
#endif
#if HAS_ALPHA_MASK
#include "lib/alpha.glsl"
#endif

// The light table, a buffer texture like the scene's other arrays (lib/scene_buffers.glsl).
layout(binding = TEXUNIT_LIGHTS) uniform usamplerBuffer lightTexels;  // 5 a light
GpuLight lightAt(uint i) {
    int k = int(5u * i);
    GpuLight l;
    l.position = uintBitsToFloat(texelFetch(lightTexels, k + 0));
    l.direction = uintBitsToFloat(texelFetch(lightTexels, k + 1));
    l.radiance = uintBitsToFloat(texelFetch(lightTexels, k + 2));
    l.params = uintBitsToFloat(texelFetch(lightTexels, k + 3));
    l.meta = texelFetch(lightTexels, k + 4);
    return l;
}
// Light i's inclusive cdf (params.y), the one word the light selection reads.
float lightCdfAt(uint i) { return uintBitsToFloat(texelFetch(lightTexels, int(5u * i + 3u)).y); }

struct LightSample {
    vec3 direction;      // unit, from the shading point to the light
    vec3 target;         // end of the shadow ray
    float maxDistance;   // shadow-ray tmax
    vec3 weight;         // incident radiance * cos(light) / pdf (solid-angle measure), no BSDF
    float pdf;           // solid-angle pdf of the sample (for MIS); 0 for delta lights
    bool valid;
};

// A uniformly distributed point on an emissive triangle, with its unit normal
// (winding's front) and area; area 0 marks a degenerate triangle.
struct TrianglePoint {
    vec3 position;
    vec3 normal;
    float area;
    float offsetScale;  // for offsetRayOrigin: the triangle's largest coordinate
    vec3 emission;      // the emissive texture there (1 without one) times the alpha
                        // coverage: the light table selects by emissiveFactor, each
                        // sample carries the rest
};

// The emissive texture of material `m` at barycentrics b of the triangle whose shading
// record is `corners` (1 without one).
vec3 emissiveTexel(uvec4 corners, GpuMaterial m, vec2 b) {
#if HAS_EMISSIVE_TEXTURE && HAS_TEXTURES
    uint tex = MATERIAL_EMISSIVE_TEXTURE(m.meta);
    if (tex != NO_TEXTURE) return sampleTexture(tex, texCoordsAt(corners, m, b.x, b.y)).rgb;
#endif
    return vec3(1.0);
}

TrianglePoint sampleTrianglePoint(uint triangle, vec2 u) {
    GpuTriangle tri = triangleAt(triangle);
    vec2 b = sampleTriangleBarycentrics(u);
    TrianglePoint t;
    t.position = (1.0 - b.x - b.y) * tri.v0.xyz + b.x * tri.v1.xyz + b.y * tri.v2.xyz;
    vec3 c = cross(tri.v1.xyz - tri.v0.xyz, tri.v2.xyz - tri.v0.xyz);
    t.area = 0.5 * length(c);
    t.offsetScale = rayOffsetScale(tri.v0.xyz, tri.v1.xyz, tri.v2.xyz);
    t.normal = t.area > 0.0 ? c / (2.0 * t.area) : vec3(0.0, 0.0, 1.0);
    // One read of the triangle's shading record and material for both.
    uvec4 corners = shadingAt(triangle).meta;
    GpuMaterial m = materialAt(SHADING_MATERIAL(corners));
    t.emission = emissiveTexel(corners, m, b);
#if HAS_ALPHA_MASK
    t.emission *= alphaCoverage(corners, m, b.x, b.y);
#endif
    return t;
}

// The first light whose inclusive cdf exceeds u (binary search).
uint selectLight(float u, uint lightCount) {
    uint lo = 0u, hi = lightCount - 1u;
    while (lo < hi) {
        uint mid = (lo + hi) >> 1u;
        if (u < lightCdfAt(mid)) hi = mid;
        else lo = mid + 1u;
    }
    return lo;
}

// glTF's spot cone: linear in cos between outer and inner, squared (KHR_lights_punctual).
float spotAttenuation(GpuLight l, vec3 travel) {
    float cd = dot(l.direction.xyz, travel);
    float scale = 1.0 / max(1e-3, l.params.w - l.params.z);
    float a = clamp((cd - l.params.z) * scale, 0.0, 1.0);
    return a * a;
}

// `cosineNormal` (unit, or 0): a constant environment is sampled by the cosine about it
// where it is given (a Lambertian hit, which no BSDF-sampled ray weighs against), and
// uniformly over the sphere where it is 0 (a glossy hit, whose MIS weight on escaping
// rays, environmentEscape, must use the same pdf).
LightSample sampleLight(vec3 p, vec3 cosineNormal, vec3 offsetOrigin, float u, vec2 u2, uint lightCount) {
    LightSample ls;
    ls.valid = false;
    ls.pdf = 0.0;
    uint index = selectLight(u, lightCount);
    GpuLight l = lightAt(index);
    float pSelect = l.params.x;
    if (pSelect <= 0.0) return ls;
    uint type = l.meta.x;
    if (type == LIGHT_TRIANGLE) {
        TrianglePoint tp = sampleTrianglePoint(l.meta.y, u2);
        vec3 q = tp.position, nl = tp.normal;
        float area = tp.area;
        vec3 d = q - p;
        float dist2 = dot(d, d);
        if (!(dist2 > 0.0) || !(area > 0.0)) return ls;
        float dist = sqrt(dist2);
        vec3 wi = d / dist;
        float cosSigned = -dot(wi, nl);
        if (l.meta.z == 0u && cosSigned <= 0.0) return ls;  // one-sided: back face is dark
        float cosLight = abs(cosSigned);
        // The shadow ray ends just off the light on p's side, so the light never
        // occludes itself.
        ls.target = offsetRayOrigin(q, cosSigned > 0.0 ? nl : -nl, tp.offsetScale);
        ls.direction = wi;
        ls.maxDistance = length(ls.target - offsetOrigin);
        ls.weight = l.radiance.rgb * tp.emission * (cosLight * area / (dist2 * pSelect));
        ls.pdf = pSelect * dist2 / max(1e-30, cosLight * area);
        ls.valid = cosLight > 0.0;
        return ls;
    }
    if (type == LIGHT_ENVIRONMENT) {
        float pdf;
        if (environmentWidth(l) == 0u && dot(cosineNormal, cosineNormal) > 0.0) {
            ls.direction = sampleCosineHemisphere(cosineNormal, u2);
            pdf = max(dot(ls.direction, cosineNormal), 0.0) * INV_PI;
        } else {
            ls.direction = sampleEnvironment(l, u2, pdf);
        }
        ls.maxDistance = 1e30;
        ls.target = p + ls.direction * 1e30;
        ls.pdf = pSelect * pdf;
        ls.weight = pdf > 0.0 ? environmentRadiance(l, ls.direction) / ls.pdf : vec3(0.0);
        ls.valid = pdf > 0.0;
        return ls;
    }
    if (type == LIGHT_DIRECTIONAL) {
        ls.direction = -l.direction.xyz;
        ls.maxDistance = 1e30;
        ls.target = p + ls.direction * 1e30;
        ls.weight = l.radiance.rgb / pSelect;
        ls.valid = true;
        return ls;
    }
    vec3 d = l.position.xyz - p;
    float dist2 = dot(d, d);
    if (!(dist2 > 0.0)) return ls;
    float dist = sqrt(dist2);
    ls.direction = d / dist;
    ls.target = l.position.xyz;
    ls.maxDistance = length(l.position.xyz - offsetOrigin);
    float falloff = type == LIGHT_SPOT ? spotAttenuation(l, -ls.direction) : 1.0;
    ls.weight = l.radiance.rgb * (falloff / (dist2 * pSelect));
    ls.valid = falloff > 0.0;
    return ls;
}

// The solid-angle pdf with which sampleLight picks a point of an emissive triangle
// seen at distance `dist` under cosine `cosLight` (its selection probability is its
// share of LightTable::totalPower, sides x pi x area x luminance(emission); the area
// cancels). 0 when there is no power to share.
float triangleLightPdf(vec3 emission, bool doubleSided, float dist, float cosLight) {
    float totalPower = frame.camera.z;
    if (!(totalPower > 0.0) || !(cosLight > 0.0)) return 0.0;
    float luminance = dot(emission, vec3(0.2126, 0.7152, 0.0722));
    return (doubleSided ? 2.0 : 1.0) * PI * luminance * dist * dist / (cosLight * totalPower);
}

// What a ray escaping the scene along w sees: the environment's radiance (0 without
// one). bsdfPdf > 0 marks a BSDF-sampled ray that next-event estimation could also have
// drawn (RAY_FLAG_EMISSION): its radiance is weighted by the power heuristic against
// the environment's share of the light selection times its pdf, as sampleLight's is.
vec3 environmentEscape(vec3 w, float bsdfPdf) {
    uint index = uint(frame.camera.w);
    if (index == 0u) return vec3(0.0);
    GpuLight l = lightAt(index - 1u);
    vec3 radiance = environmentRadiance(l, w);
    if (bsdfPdf > 0.0) {
        float lightPdf = l.params.x * environmentPdf(l, w);
        radiance *= bsdfPdf * bsdfPdf / (bsdfPdf * bsdfPdf + lightPdf * lightPdf);
    }
    return radiance;
}

#endif
