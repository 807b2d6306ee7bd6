// One bounce of every live photon (Purcell et al. 2003, §2.1; Jensen 2001, ch. 5):
// at a hit with a non-delta part (diffuse or glossy: pbrt-v4's SPPM) the photon is stored — tagged DIRECT at its first hit, CAUSTIC
// when only mirrors and glass lie between it and the light, global otherwise — and
// continues by Russian roulette with the albedo as survival probability; at a mirror
// or glass hit it reflects or refracts (Fresnel chooses) and is never stored.
// Without a caustic map (u_separateCaustic = 0) caustic photons are stored in the
// global buffer, where the global estimate counts them like any other.
// Continuing photons are appended to RAYS_OUT (compaction); the one-thread queue
// pass makes them the next bounce's queue.
//   in:  RAYS_IN, HITS, scene buffers, FrameBlock
//   out: CAUSTIC_PHOTONS / GLOBAL_PHOTONS + PHOTON_COUNTERS (counts and the bounds of
//        the stored photons), RAYS_OUT + queue.nextRayCount, and with
//        u_lightVertices != 0 LIGHT_VERTICES: each caustic photon stored on a
//        Lambertian surface, for its connection to the camera (camera_connect.comp)
// At a glossy (GGX) hit it continues by sampling the BRDF, with Russian roulette on
// the sample's weight.
// Variant defines: HAS_MIRROR, HAS_GLASS, HAS_TEXTURES, HAS_MICROFACET (as for the
// eye passes).
#define WAVEFRONT_RAYS
#include "lib/dispatch.glsl"
#include "lib/frame.glsl"
#include "lib/rng.glsl"
#include "lib/photon_sequence.glsl"
#include "lib/wavefront.glsl"
#include "lib/surface.glsl"
#include "lib/specular.glsl"
#include "lib/ray_offset.glsl"
#include "lib/sampling.glsl"
#include "shared/photon_types.h"
#include "lib/view_occupancy.glsl"


layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_PHOTON_COUNTERS) restrict coherent buffer Counters { GpuPhotonCounters counters; };
layout(std430, binding = BINDING_CAUSTIC_PHOTONS) writeonly restrict buffer Caustic { GpuPhoton causticPhotons[]; };
layout(std430, binding = BINDING_GLOBAL_PHOTONS) writeonly restrict buffer Global { GpuPhoton globalPhotons[]; };
layout(std430, binding = BINDING_LIGHT_VERTICES) restrict buffer LightVertices {
    GpuLightVertexCount lightVertexCount;
    GpuLightVertex lightVertices[];
};

uniform uint u_causticCapacity;
uniform uint u_globalCapacity;
uniform uint u_storeDirect;  // 1 when a final gather will read direct photons
// 1: caustic photons go to the caustic buffer (the render has a caustic map); 0: they
// join the global buffer, flagged CAUSTIC, so no light is lost without a caustic map.
uniform uint u_separateCaustic;
// What this photon pass stores: 0 everything; 1 all but caustic photons (a targeted
// pass makes the caustic map); 2 only caustic photons, and a path ends at its first
// diffuse hit (the targeted pass itself).
uniform uint u_storeMode;
uniform uint u_maxBounces;
uniform uint u_lightVertices;  // capacity of LIGHT_VERTICES; 0: no camera connections

const uint PHOTON_STREAM = 0x10000u;
const uint PATH_SPECULAR_ONLY = 1u;

void continuePhoton(GpuRay ray, vec3 origin, vec3 direction, vec3 power, uint flags) {
    uint bounces = ray.meta.y + 1u;
    if (bounces >= u_maxBounces) return;
    if (!(max(power.r, max(power.g, power.b)) > 0.0)) return;
    uint slot = atomicAdd(queue.nextRayCount, 1u);
    GpuRay next;
    next.origin = vec4(origin, 0.0);
    next.direction = vec4(direction, 0.0);
    next.throughput = vec4(power, 0.0);
    next.meta = uvec4(ray.meta.x, bounces, flags, ray.meta.w);  // w: the photon's tag
    raysOut[slot] = next;
}

const uint STORED_NONE = 0u;
const uint STORED_CAUSTIC = 1u;
const uint STORED_GLOBAL = 2u;

// Stores the photon where it belongs; returns which buffer took it (STORED_*).
// `side`: the surface's geometric normal on the side the photon came from.
uint storePhoton(GpuRay ray, vec3 position, vec3 side) {
    bool direct = ray.meta.y == 0u;
    bool caustic = !direct && (ray.meta.z & PATH_SPECULAR_ONLY) != 0u;
    if (direct && u_storeDirect == 0u) return STORED_NONE;
    if (caustic ? u_storeMode == 1u : u_storeMode == 2u) return STORED_NONE;
    GpuPhoton p;
    // The w words, for the emission guide's usefulness pass (photon_usefulness.comp):
    // the side the photon landed on, and its tag (which guide cell emitted it).
    p.position = vec4(position, uintBitsToFloat(PHOTON_WORD_MARK | normalSideBits(side)));
    p.power = vec4(ray.throughput.rgb, uintBitsToFloat(PHOTON_WORD_MARK | (ray.meta.w & PHOTON_TAG_MASK)));
    uint flags = (caustic ? PHOTON_FLAG_CAUSTIC : 0u) | (direct ? PHOTON_FLAG_DIRECT : 0u);
    p.direction = vec4(ray.direction.xyz, uintBitsToFloat(flags));
    if (caustic && u_separateCaustic != 0u) {
        uint slot = atomicAdd(counters.caustic, 1u);
        if (slot < u_causticCapacity) causticPhotons[slot] = p;
        else atomicAdd(counters.causticDropped, 1u);
        return STORED_CAUSTIC;
    }
    uint slot = atomicAdd(counters.global, 1u);
    if (slot < u_globalCapacity) globalPhotons[slot] = p;
    else atomicAdd(counters.globalDropped, 1u);
    return STORED_GLOBAL;
}

// Keeps a caustic photon on a Lambertian surface for its connection to the camera.
void recordLightVertex(GpuRay ray, Surface s, vec3 baseColor) {
    uint slot = atomicAdd(lightVertexCount.count, 1u);
    if (slot >= u_lightVertices) {
        atomicAdd(lightVertexCount.dropped, 1u);
        return;
    }
    GpuLightVertex v;
    v.position = vec4(s.position, 0.0);
    v.origin = vec4(offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale), 0.0);
    v.normal = vec4(s.shadingNormal, 0.0);
    v.value = vec4(ray.throughput.rgb * baseColor * (1.0 / PI), 0.0);
    lightVertices[slot] = v;
}

// Float bits as a uint whose order is the floats' order (negatives flipped).
uint photonOrderedBits(float f) {
    uint u = floatBitsToUint(f);
    return (u & 0x80000000u) != 0u ? ~u : (u | 0x80000000u);
}

// The work group's bounds of stored photons: caustic min xyz, caustic max xyz, global
// min xyz, global max xyz, reduced in shared memory and merged into the counters once
// per group, so that photons do not all contend for the same six words.
shared uint s_bounds[12];

void boundsBegin() {
    uint t = gl_LocalInvocationIndex;
    if (t < 12u) s_bounds[t] = (t % 6u) < 3u ? 0xffffffffu : 0u;
    barrier();
}

void boundsAdd(uint stored, vec3 position) {
    if (stored == STORED_NONE) return;
    uint base = stored == STORED_CAUSTIC ? 0u : 6u;
    for (int a = 0; a < 3; ++a) {
        uint bits = photonOrderedBits(position[a]);
        atomicMin(s_bounds[base + uint(a)], bits);
        atomicMax(s_bounds[base + 3u + uint(a)], bits);
    }
}

void boundsEnd() {
    barrier();
    uint t = gl_LocalInvocationIndex;
    if (t == 0u && s_bounds[0] != 0xffffffffu) {
        atomicMin(counters.causticMin.x, s_bounds[0]);
        atomicMin(counters.causticMin.y, s_bounds[1]);
        atomicMin(counters.causticMin.z, s_bounds[2]);
        atomicMax(counters.causticMax.x, s_bounds[3]);
        atomicMax(counters.causticMax.y, s_bounds[4]);
        atomicMax(counters.causticMax.z, s_bounds[5]);
    }
    if (t == 1u && s_bounds[6] != 0xffffffffu) {
        atomicMin(counters.globalMin.x, s_bounds[6]);
        atomicMin(counters.globalMin.y, s_bounds[7]);
        atomicMin(counters.globalMin.z, s_bounds[8]);
        atomicMax(counters.globalMax.x, s_bounds[9]);
        atomicMax(counters.globalMax.y, s_bounds[10]);
        atomicMax(counters.globalMax.z, s_bounds[11]);
    }
}

// Scatters photon i; returns what it stored (STORED_*) and where.
uint scatterPhoton(uint i, out vec3 position) {
    position = vec3(0.0);
    if (i >= queue.rayCount) return STORED_NONE;
    GpuRay ray = raysIn[i];
    GpuHit hit = hits[i];
    if (hit.triangle == NO_HIT) return STORED_NONE;
    if (!(max(ray.throughput.r, max(ray.throughput.g, ray.throughput.b)) > 0.0)) return STORED_NONE;

    vec3 d = ray.direction.xyz;
    Surface s = surfaceAt(hit, d);
    GpuMaterial m = materialAt(s);
    ray.throughput.rgb *= volumeTransmittance(s, m, hit.t);
    Rng rng = rngCreate(jobSeed(), passIndex(), ray.meta.x, PHOTON_STREAM + 1u + ray.meta.y);
    vec3 baseColor = baseColorAt(s);
    vec3 power = ray.throughput.rgb;
    // Stored wherever the surface has a non-delta part, before a lobe is chosen, so
    // the map holds the whole incident flux (the eye weighs its own lobe choice).
    uint stored = STORED_NONE;
    if (materialHasNonDelta(m)) {
        stored = storePhoton(ray, s.position, s.geometricNormal);
        position = s.position;
        if (stored == STORED_CAUSTIC && u_lightVertices != 0u && materialLambertian(m))
            recordLightVertex(ray, s, baseColor);
    }
    SpecularBounce bounce = scatterSpecular(s, m, d, baseColor, rng);
    if (bounce.specular) {
        continuePhoton(ray, bounce.origin, bounce.direction, power * bounce.weight, ray.meta.z);
        return stored;
    }
    if (u_storeMode == 2u) return stored;  // beyond a diffuse hit no path is caustic
    vec3 origin = offsetRayOrigin(s.position, s.geometricNormal, s.offsetScale);
#if HAS_MICROFACET
    if (bounce.glossy) {
        // Glossy: a BRDF sample, then Russian roulette on its weight.
        ShadingFrame frame = shadingFrame(s.shadingNormal);
        BrdfSample bs = brdfSample(bounce.brdf, toLocal(frame, -d), vec3(rngNext(rng), rngNext2(rng)));
        if (!bs.valid) return stored;
        vec3 wi = toWorld(frame, bs.wi);
        if (dot(wi, s.geometricNormal) <= 0.0) return stored;
        float surviveGlossy = min(1.0, brdfMax(bs.weight));
        if (!(rngNext(rng) < surviveGlossy)) return stored;
        continuePhoton(ray, origin, wi, power * bs.weight / surviveGlossy, 0u);
        return stored;
    }
#endif
    // Diffuse: survive with probability max(albedo) (Russian roulette), which keeps
    // the expected power of the continuing photon equal to power * albedo. The first
    // bounces take the pass's stratified numbers (lib/photon_sequence.glsl), the
    // survival's remainder the direction's first.
    float survive = min(1.0, max(baseColor.r, max(baseColor.g, baseColor.b)));
    vec2 u = ray.meta.y < PHOTON_SEQUENCE_BOUNCES ? photonBounceNumbers(jobSeed(), passIndex(), ray.meta.x, ray.meta.y)
                                                  : rngNext2(rng);
    if (!(u.x < survive)) return stored;
    u.x = min(u.x / survive, 1.0 - 1.0 / 16777216.0);
    vec3 w = sampleCosineHemisphere(s.shadingNormal, u);
    if (dot(w, s.geometricNormal) <= 0.0) return stored;  // below the real surface: absorbed
    continuePhoton(ray, origin, w, power * baseColor / survive, 0u);
    return stored;
}

void main() {
    boundsBegin();
    vec3 position;
    uint stored = scatterPhoton(globalIndex(), position);
    boundsAdd(stored, position);
    boundsEnd();
}
