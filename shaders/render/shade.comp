// Shading of every queued eye-ray hit (Purcell et al. 2003, §2.4, before photons):
//  - emission seen directly or through mirrors and glass is added to the path,
//  - a diffuse hit ends the path with next-event estimation: one light is picked by
//    power and a shadow ray queued toward a sampled point on it (soft shadows),
//  - a mirror or glass hit continues the path: the next ray is appended to RAYS_OUT,
//    glass choosing reflection or refraction by its Fresnel reflectance.
// A material is a stochastic mix of lobes (GpuMaterial): one is chosen per hit.
//   in:  RAYS_IN, HITS, scene buffers, FrameBlock
//   out: PASS_RADIANCE (emission), SHADOW_RAYS + queue.shadowCount,
//        RAYS_OUT + queue.nextRayCount
// With photon maps (HAS_PHOTONS), a diffuse hit also queues a photon-map estimate
// (caustic map when HAS_CAUSTIC_MAP, global map), or with FINAL_GATHER = N > 0 spawns
// N gather rays whose diffuse hits read the global map (Purcell et al. 2003, §2.4).
// Variant defines (only what a scene uses is compiled): HAS_MIRROR, HAS_GLASS,
// HAS_TEXTURES, HAS_LIGHTS, HAS_PHOTONS, HAS_CAUSTIC_MAP, FINAL_GATHER.
#define WAVEFRONT_RAYS
#define WAVEFRONT_SHADOW
#define WAVEFRONT_RADIANCE
#define WAVEFRONT_ESTIMATES
#include "lib/dispatch.glsl"
#include "lib/frame.glsl"
#include "lib/eye_rng.glsl"
#include "lib/wavefront.glsl"
#include "lib/surface.glsl"
#include "lib/lights.glsl"
#include "lib/specular.glsl"
#include "lib/ray_offset.glsl"

#ifndef HAS_LIGHTS
#define HAS_LIGHTS 1
#endif
#ifndef HAS_PHOTONS
#define HAS_PHOTONS 1
#endif
#ifndef HAS_CAUSTIC_MAP
#define HAS_CAUSTIC_MAP 1
#endif
#ifndef FINAL_GATHER
#define FINAL_GATHER 0
#endif

uniform uint u_waveSize;  // radiance slots per gather layer

layout(local_size_x = WORKGROUP_SIZE) in;

void appendRay(GpuRay ray, vec3 origin, vec3 direction, vec3 throughput, uint radianceSlot, uint flags) {
    uint depth = ray.meta.y + 1u;
    if (depth >= maxDepth()) return;
    if (!(max(throughput.r, max(throughput.g, throughput.b)) > 0.0)) return;
    uint slot = atomicAdd(queue.nextRayCount, 1u);
    GpuRay next;
    next.origin = vec4(origin, 0.0);
    next.direction = vec4(direction, 0.0);
    next.throughput = vec4(throughput, 0.0);
    next.meta = uvec4(radianceSlot, depth, ray.meta.z, flags);
    raysOut[slot] = next;
}

void continuePath(GpuRay ray, vec3 origin, vec3 direction, vec3 weight) {
    appendRay(ray, origin, direction, ray.throughput.rgb * weight, ray.meta.x, ray.meta.w);
}

#if HAS_PHOTONS
void queueEstimate(GpuRay ray, Surface s, vec3 albedo, uint maps) {
    if (maps == 0u) return;
    uint slot = atomicAdd(queue.estimateCount, 1u);
    GpuEstimateQuery q;
    q.position = vec4(s.position, 0.0);
    q.normal = vec4(s.shadingNormal, 0.0);
    q.weight = vec4(ray.throughput.rgb * albedo, 0.0);
    q.meta = uvec4(ray.meta.x, maps, ray.meta.z, ray.meta.x / u_waveSize);  // slot, maps, pixel, layer
    estimateQueries[slot] = q;
}

#if FINAL_GATHER > 0
// N cosine-distributed rays: each carries albedo / N (the cosine and 1/pi of the BRDF
// cancel against the pdf) into its own radiance slot of the pixel.
void spawnGatherRays(GpuRay ray, Surface s, vec3 albedo, inout Rng rng) {
    vec3 origin = offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale);
    vec3 weight = ray.throughput.rgb * albedo / float(FINAL_GATHER);
    for (uint j = 0u; j < uint(FINAL_GATHER); ++j) {
        vec3 w = sampleCosineHemisphere(s.shadingNormal, rngNext2(rng));
        if (dot(w, s.geometricNormal) <= 0.0) continue;
        appendRay(ray, origin, w, weight, ray.meta.x + (j + 1u) * u_waveSize, RAY_FLAG_GATHER);
    }
}
#endif
#endif

void queueDirectLight(GpuRay ray, Surface s, vec3 albedo, inout Rng rng) {
#if HAS_LIGHTS
    uint lightCount = frame.counts.y;
    if (lightCount == 0u) return;
    vec3 origin = offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale);
    float u = rngNext(rng);
    vec2 u2 = rngNext2(rng);
    LightSample ls = sampleLight(s.position, origin, u, u2, lightCount);
    if (!ls.valid) return;
    // The light must be above both the geometric and the shading surface.
    float cosGeometric = dot(ls.direction, s.geometricNormal);
    float cosShading = dot(ls.direction, s.shadingNormal);
    if (cosGeometric <= 0.0 || cosShading <= 0.0) return;
    vec3 contribution = ray.throughput.rgb * albedo * INV_PI * cosShading * ls.weight;
    if (!(max(contribution.r, max(contribution.g, contribution.b)) > 0.0)) return;
    uint slot = atomicAdd(queue.shadowCount, 1u);
    GpuShadowRay sr;
    vec3 d = ls.target - origin;
    float len = length(d);
    sr.origin = vec4(origin, ls.maxDistance >= 1e29 ? 1e30 : len);
    sr.direction = vec4(ls.maxDistance >= 1e29 ? ls.direction : d / len, 0.0);
    sr.contribution = vec4(contribution, 0.0);
    sr.meta = uvec4(ray.meta.x, 0u, 0u, 0u);
    shadowRays[slot] = sr;
#endif
}

void main() {
    uint i = globalIndex();
    if (i >= queue.rayCount) return;
    GpuRay ray = raysIn[i];
    GpuHit hit = hits[i];
    if (hit.triangle == NO_HIT) return;  // no environment light: the path ends

    vec3 d = ray.direction.xyz;
    Surface s = surfaceAt(hit, d);
    GpuMaterial m = materials[s.material];
    uint path = ray.meta.x;

    // Rays in this queue come from the camera or a specular bounce, which next-event
    // estimation cannot reach, so emission they hit is always counted.
    // Gather rays ignore emitters: what they would see, next-event estimation and the
    // caustic map already count.
    bool gather = (ray.meta.w & RAY_FLAG_GATHER) != 0u;
    bool emitsHere = s.frontFace || (m.meta.y & MATERIAL_FLAG_DOUBLE_SIDED) != 0u;
    if (emitsHere && !gather) passRadiance[path].rgb += ray.throughput.rgb * m.emission.rgb;

    // One stream per pixel, depth and slot layer: the gather rays of a pixel differ.
    Rng rng = eyeVertexRng(jobSeed(), passIndex(), ray.meta.z, ray.meta.y, path / u_waveSize);
    vec3 baseColor = baseColorAt(s);
    SpecularBounce bounce = scatterSpecular(s, m, d, baseColor, rng);
    if (bounce.specular) {
        continuePath(ray, bounce.origin, bounce.direction, bounce.weight);
        return;
    }
    // Diffuse: the path ends here, with direct light, caustics and indirect light.
    if (!gather) queueDirectLight(ray, s, baseColor, rng);
#if HAS_PHOTONS
    uint maps = HAS_CAUSTIC_MAP != 0 ? ESTIMATE_CAUSTIC : 0u;
#if FINAL_GATHER > 0
    if (gather) maps |= ESTIMATE_GLOBAL;
    else spawnGatherRays(ray, s, baseColor, rng);
#else
    maps |= ESTIMATE_GLOBAL;
#endif
    queueEstimate(ray, s, baseColor, maps);
#endif
}
