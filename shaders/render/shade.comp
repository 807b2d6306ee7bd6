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
// A glossy hit (HAS_MICROFACET, shadeGlossy) ends the path too, with MIS direct
// light and BRDF-weighted photon estimates.
// Variant defines (only what a scene uses is compiled): HAS_MIRROR, HAS_GLASS,
// HAS_TEXTURES, HAS_LIGHTS, HAS_PHOTONS, HAS_CAUSTIC_MAP, FINAL_GATHER, HAS_MICROFACET.
#define WAVEFRONT_RAYS
#define WAVEFRONT_SHADOW
#define WAVEFRONT_RADIANCE
#define WAVEFRONT_ESTIMATES
#include "lib/dispatch.glsl"
#include "lib/frame.glsl"
#include "lib/eye_rng.glsl"
#include "lib/pixel_sequence.glsl"
#include "lib/wavefront.glsl"
#ifndef HAS_ALPHA_MASK
#define HAS_ALPHA_MASK 1
#endif
// A photon-map query's cover test (queryCoverDistance) honours cut-outs like every ray,
// so the alpha test that filters the traversal comes before lib/surface.glsl includes
// it; what the test needs stands outside the #if (the include loader takes each file
// once, whatever the branch).
#include "lib/material_textures.glsl"
#include "lib/rng.glsl"
#if HAS_ALPHA_MASK
#include "lib/alpha_mask.glsl"
#endif
#include "lib/surface.glsl"
#include "lib/lights.glsl"
#include "lib/specular.glsl"
#include "lib/ray_offset.glsl"
#include "lib/gather_radius.glsl"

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
// The largest radius a kNN or fixed-radius estimate of this pass gathers within (0
// when every map is SPPM's): how far the query's cover is looked for.
uniform float u_coverRadius;
// The largest radius any estimate of this pass gathers within (SPPM's cap included):
// how far walls beside the query are looked for (lib/gather_walls.glsl); 0: none.
uniform float u_wallRadius;
// The walls' rays turn by a random angle per pixel, slot layer and pass.
const uint WALL_ANGLE_STREAM = 0x30000u;

layout(local_size_x = WORKGROUP_SIZE) in;

void appendRayPdf(GpuRay ray, vec3 origin, vec3 direction, vec3 throughput, uint radianceSlot, uint flags,
                  float bsdfPdf) {
    uint depth = ray.meta.y + 1u;
    if (depth >= maxDepth()) return;
    if (!(max(throughput.r, max(throughput.g, throughput.b)) > 0.0)) return;
    uint slot = atomicAdd(queue.nextRayCount, 1u);
    GpuRay next;
    next.origin = vec4(origin, 0.0);
    next.direction = vec4(direction, bsdfPdf);
    next.throughput = vec4(throughput, 0.0);
    next.meta = uvec4(radianceSlot, depth, ray.meta.z, flags);
    raysOut[slot] = next;
}

void appendRay(GpuRay ray, vec3 origin, vec3 direction, vec3 throughput, uint radianceSlot, uint flags) {
    appendRayPdf(ray, origin, direction, throughput, radianceSlot, flags, 0.0);
}

void continuePath(GpuRay ray, vec3 origin, vec3 direction, vec3 weight) {
    appendRay(ray, origin, direction, ray.throughput.rgb * weight, ray.meta.x, ray.meta.w);
}

#if HAS_PHOTONS
// How far the query's gather disc may reach: the distance to a cover straight above
// it, or u_coverRadius where there is none (lib/gather_radius.glsl). Traced here, once
// a query, for every map the query reads.
float queryCoverDistance(Surface s) {
    return u_coverRadius > 0.0 ? gatherRadius(s.position, s.geometricNormal, s.offsetScale, u_coverRadius)
                               : u_coverRadius;
}

// The walls beside the query, into its wall fields (cover: its cover distance).
void queryWalls(GpuRay ray, Surface s, uint slot, float cover) {
    uvec4 normals;
    vec4 distances;
    // The rays' angle: the pixel's own over passes for the eye path, random for gather rays.
    float angle;
    if (ray.meta.x < u_waveSize) {
        uint pixel = ray.meta.z;
        angle = pixelSequencePair(jobSeed(), sequenceHalf(), sequenceSample(), pixel, PIXEL_SEQUENCE_CAMERA, 1u).x;
    } else {
        Rng rng = rngCreate(jobSeed(), passIndex(), ray.meta.z, WALL_ANGLE_STREAM + ray.meta.x / u_waveSize);
        angle = rngNext(rng);
    }
    findGatherWalls(s.position, s.geometricNormal, s.offsetScale, u_wallRadius, cover, 2.0 * PI * angle, normals,
                    distances);
    estimateQueries[slot].wallNormals = normals;
    estimateQueries[slot].wallDistances = distances;
}

void queueEstimate(GpuRay ray, Surface s, vec3 albedo, uint maps) {
    if (maps == 0u) return;
    uint slot = atomicAdd(queue.estimateCount, 1u);
    float cover = queryCoverDistance(s);
    queryWalls(ray, s, slot, cover);
    // Field by field: a Lambertian query leaves the glossy fields (outgoing, brdf*)
    // unwritten, so it costs what it did before they existed.
    estimateQueries[slot].position = vec4(s.position, cover);
    estimateQueries[slot].normal = vec4(s.shadingNormal, 0.0);
    estimateQueries[slot].weight = vec4(ray.throughput.rgb * albedo, 0.0);
    estimateQueries[slot].meta = uvec4(ray.meta.x, maps, ray.meta.z, ray.meta.x / u_waveSize);  // slot, maps, pixel, layer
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

void queueShadowRay(GpuRay ray, vec3 origin, LightSample ls, vec3 contribution) {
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
}

// The light and BSDF samples of a vertex: the eye path's own (slot layer 0) from its
// pixel's set over passes (lib/pixel_sequence.glsl), a gather ray's from its stream.
VertexNumbers vertexNumbers(GpuRay ray, inout Rng rng) {
    if (ray.meta.x < u_waveSize)
        return pixelVertexNumbers(jobSeed(), sequenceHalf(), sequenceSample(), ray.meta.z, ray.meta.y);
    float pick = rngNext(rng);
    vec2 point = rngNext2(rng);
    return VertexNumbers(pick, point, vec3(rngNext(rng), rngNext2(rng)));
}

void queueDirectLight(GpuRay ray, Surface s, vec3 albedo, VertexNumbers numbers) {
#if HAS_LIGHTS
    uint lightCount = frame.counts.y;
    if (lightCount == 0u) return;
    vec3 origin = offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale);
    LightSample ls = sampleLight(s.position, s.shadingNormal, origin, numbers.lightPick, numbers.lightPoint,
                                 lightCount);
    if (!ls.valid) return;
    // The light must be above both the geometric and the shading surface.
    float cosGeometric = dot(ls.direction, s.geometricNormal);
    float cosShading = dot(ls.direction, s.shadingNormal);
    if (cosGeometric <= 0.0 || cosShading <= 0.0) return;
    queueShadowRay(ray, origin, ls, ray.throughput.rgb * albedo * INV_PI * cosShading * ls.weight);
#endif
}

#if HAS_MICROFACET
float powerHeuristic(float a, float b) {
    float a2 = a * a, b2 = b * b;
    return a2 + b2 > 0.0 ? a2 / (a2 + b2) : 0.0;
}

// The MIS weight of emission that a RAY_FLAG_EMISSION ray met: its BSDF pdf against
// the pdf with which light sampling would have picked the same point.
float emissionMisWeight(GpuRay ray, GpuHit hit, Surface s, GpuMaterial m) {
    float cosLight = abs(dot(ray.direction.xyz, s.geometricNormal));
    bool doubleSided = (m.meta.y & MATERIAL_FLAG_DOUBLE_SIDED) != 0u;
    float lightPdf = triangleLightPdf(m.emission.rgb, doubleSided, hit.t, cosLight);
    return powerHeuristic(ray.direction.w, lightPdf);
}

// A glossy hit (the GGX BRDF b) ends the eye path as a diffuse one does, with
//  - direct light by light sampling and BSDF sampling, combined by the power
//    heuristic (Veach 1997): a shadow ray, and a RAY_FLAG_EMISSION ray that only
//    collects the emission it meets;
//  - the photon maps' estimates with the BRDF evaluated for each photon (ESTIMATE_BSDF),
//    or, with FINAL_GATHER, BRDF-sampled gather rays for the global map.
void shadeGlossy(GpuRay ray, Surface s, vec3 d, Brdf b, bool gather, VertexNumbers numbers, inout Rng rng) {
    ShadingFrame sf = shadingFrame(s.shadingNormal);
    vec3 wo = toLocal(sf, -d);
    if (wo.z <= 0.0) return;  // seen from below its shading normal: no reflection
    vec3 origin = offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale);
#if HAS_LIGHTS
    if (!gather && frame.counts.y > 0u) {
        LightSample ls = sampleLight(s.position, vec3(0.0), origin, numbers.lightPick, numbers.lightPoint,
                                     frame.counts.y);
        if (ls.valid && dot(ls.direction, s.geometricNormal) > 0.0) {
            vec3 wi = toLocal(sf, ls.direction);
            float misLight = ls.pdf > 0.0 ? powerHeuristic(ls.pdf, brdfPdf(b, wo, wi)) : 1.0;
            queueShadowRay(ray, origin, ls, ray.throughput.rgb * brdfEval(b, wo, wi) * wi.z * ls.weight * misLight);
        }
        BrdfSample bs = brdfSample(b, wo, numbers.bsdf);
        vec3 wi = toWorld(sf, bs.wi);
        if (bs.valid && dot(wi, s.geometricNormal) > 0.0)
            appendRayPdf(ray, origin, wi, ray.throughput.rgb * bs.weight, ray.meta.x, RAY_FLAG_EMISSION, bs.pdf);
    }
#endif
#if HAS_PHOTONS
    uint maps = HAS_CAUSTIC_MAP != 0 ? ESTIMATE_CAUSTIC : 0u;
#if FINAL_GATHER > 0
    if (gather) {
        maps |= ESTIMATE_GLOBAL;
    } else {
        for (uint j = 0u; j < uint(FINAL_GATHER); ++j) {
            BrdfSample g = brdfSample(b, wo, vec3(rngNext(rng), rngNext2(rng)));
            vec3 w = toWorld(sf, g.wi);
            if (!g.valid || dot(w, s.geometricNormal) <= 0.0) continue;
            appendRay(ray, origin, w, ray.throughput.rgb * g.weight / float(FINAL_GATHER),
                      ray.meta.x + (j + 1u) * u_waveSize, RAY_FLAG_GATHER);
        }
    }
#else
    maps |= ESTIMATE_GLOBAL;
#endif
    if (maps == 0u) return;
    uint slot = atomicAdd(queue.estimateCount, 1u);
    GpuEstimateQuery q;
    q.position = vec4(s.position, queryCoverDistance(s));
    q.normal = vec4(s.shadingNormal, 0.0);
    q.weight = vec4(ray.throughput.rgb, 0.0);
    q.meta = uvec4(ray.meta.x, maps | ESTIMATE_BSDF, ray.meta.z, ray.meta.x / u_waveSize);
    q.outgoing = vec4(-d, sqrt(b.alpha));
    q.brdfBase = vec4(b.baseColor, b.metallic);
    q.brdfLayer = vec4(b.f0, b.specular);
    q.wallNormals = uvec4(0u);
    q.wallDistances = vec4(0.0);
    estimateQueries[slot] = q;
    queryWalls(ray, s, slot, q.position.w);
#endif
}
#endif

void main() {
    uint i = globalIndex();
    if (i >= queue.rayCount) return;
    GpuRay ray = raysIn[i];
    GpuHit hit = hits[i];
    if (hit.triangle == NO_HIT) {  // escaped: the environment light (lib/lights.glsl), if any
#if HAS_LIGHTS
        // Gather rays leave it to next-event estimation, as they do emitters.
        bool bsdfSampled = (ray.meta.w & RAY_FLAG_EMISSION) != 0u;
        if ((ray.meta.w & RAY_FLAG_GATHER) == 0u)
            passRadiance[ray.meta.x].rgb +=
                ray.throughput.rgb * environmentEscape(ray.direction.xyz, bsdfSampled ? ray.direction.w : 0.0);
#endif
        return;
    }

    vec3 d = ray.direction.xyz;
    Surface s = surfaceAt(hit, d);
    GpuMaterial m = materialAt(s);
    uint path = ray.meta.x;
    ray.throughput.rgb *= volumeTransmittance(s, m, hit.t);

    // Rays in this queue come from the camera or a specular bounce, which next-event
    // estimation cannot reach, so emission they hit is always counted.
    // Gather rays ignore emitters: what they would see, next-event estimation and the
    // caustic map already count.
    bool gather = (ray.meta.w & RAY_FLAG_GATHER) != 0u;
    bool emitsHere = s.frontFace || (m.meta.y & MATERIAL_FLAG_DOUBLE_SIDED) != 0u;
#if HAS_MICROFACET
    if ((ray.meta.w & RAY_FLAG_EMISSION) != 0u) {
        if (emitsHere && any(greaterThan(m.emission.rgb, vec3(0.0))))
            passRadiance[path].rgb += ray.throughput.rgb * emissionAt(s, m) * emissionMisWeight(ray, hit, s, m);
        return;  // an emission ray ends at its hit
    }
#endif
    if (emitsHere && !gather) passRadiance[path].rgb += ray.throughput.rgb * emissionAt(s, m);

    // One stream per pixel, depth and slot layer: the gather rays of a pixel differ.
    Rng rng = eyeVertexRng(jobSeed(), passIndex(), ray.meta.z, ray.meta.y, path / u_waveSize);
    vec3 baseColor = baseColorAt(s);
    SpecularBounce bounce = scatterSpecular(s, m, d, baseColor, rng);
    if (bounce.specular) {
        continuePath(ray, bounce.origin, bounce.direction, bounce.weight);
        return;
    }
    VertexNumbers numbers = vertexNumbers(ray, rng);
#if HAS_MICROFACET
    if (bounce.glossy) {
        shadeGlossy(ray, s, d, bounce.brdf, gather, numbers, rng);
        return;
    }
#endif
    // Diffuse: the path ends here, with direct light, caustics and indirect light.
    if (!gather) queueDirectLight(ray, s, baseColor, numbers);
#if HAS_PHOTONS
    uint maps = HAS_CAUSTIC_MAP != 0 ? ESTIMATE_CAUSTIC : 0u;
#if FINAL_GATHER > 0
    if (gather) maps |= ESTIMATE_GLOBAL;
    else spawnGatherRays(ray, s, baseColor, rng);
#else
    maps |= ESTIMATE_GLOBAL;
#endif
    // The camera's own hit on a Lambertian surface: camera connections reach its caustic too.
    if (ray.meta.y == 0u && !gather && materialLambertian(m)) maps |= ESTIMATE_PRIMARY;
    queueEstimate(ray, s, baseColor, maps);
#endif
}
