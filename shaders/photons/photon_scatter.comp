// One bounce of every live photon (Purcell et al. 2003, §2.1; Jensen 2001, ch. 5):
// at a diffuse hit the photon is stored — tagged DIRECT at its first hit, CAUSTIC
// when only mirrors and glass lie between it and the light, global otherwise — and
// continues by Russian roulette with the albedo as survival probability; at a mirror
// or glass hit it reflects or refracts (Fresnel chooses) and is never stored.
// Continuing photons are appended to RAYS_OUT (compaction); the one-thread queue
// pass makes them the next bounce's queue.
//   in:  RAYS_IN, HITS, scene buffers, FrameBlock
//   out: CAUSTIC_PHOTONS / GLOBAL_PHOTONS + PHOTON_COUNTERS, RAYS_OUT + queue.nextRayCount
// Variant defines: HAS_MIRROR, HAS_GLASS, HAS_TEXTURES (as for the eye passes).
#define WAVEFRONT_RAYS
#include "lib/dispatch.glsl"
#include "lib/frame.glsl"
#include "lib/rng.glsl"
#include "lib/wavefront.glsl"
#include "lib/surface.glsl"
#include "lib/specular.glsl"
#include "lib/ray_offset.glsl"
#include "lib/sampling.glsl"
#include "shared/photon_types.h"


layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_PHOTON_COUNTERS) restrict coherent buffer Counters { GpuPhotonCounters counters; };
layout(std430, binding = BINDING_CAUSTIC_PHOTONS) writeonly restrict buffer Caustic { GpuPhoton causticPhotons[]; };
layout(std430, binding = BINDING_GLOBAL_PHOTONS) writeonly restrict buffer Global { GpuPhoton globalPhotons[]; };

uniform uint u_causticCapacity;
uniform uint u_globalCapacity;
uniform uint u_storeDirect;  // 1 when a final gather will read direct photons
// What this photon pass stores: 0 everything; 1 all but caustic photons (a targeted
// pass makes the caustic map); 2 only caustic photons, and a path ends at its first
// diffuse hit (the targeted pass itself).
uniform uint u_storeMode;
uniform uint u_maxBounces;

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
    next.meta = uvec4(ray.meta.x, bounces, flags, 0u);
    raysOut[slot] = next;
}

void storePhoton(GpuRay ray, vec3 position) {
    bool direct = ray.meta.y == 0u;
    bool caustic = !direct && (ray.meta.z & PATH_SPECULAR_ONLY) != 0u;
    if (direct && u_storeDirect == 0u) return;
    if (caustic ? u_storeMode == 1u : u_storeMode == 2u) return;
    GpuPhoton p;
    p.position = vec4(position, 0.0);
    p.power = vec4(ray.throughput.rgb, 0.0);
    uint flags = (caustic ? PHOTON_FLAG_CAUSTIC : 0u) | (direct ? PHOTON_FLAG_DIRECT : 0u);
    p.direction = vec4(ray.direction.xyz, uintBitsToFloat(flags));
    if (caustic) {
        uint slot = atomicAdd(counters.caustic, 1u);
        if (slot < u_causticCapacity) causticPhotons[slot] = p;
        else atomicAdd(counters.causticDropped, 1u);
    } else {
        uint slot = atomicAdd(counters.global, 1u);
        if (slot < u_globalCapacity) globalPhotons[slot] = p;
        else atomicAdd(counters.globalDropped, 1u);
    }
}

void main() {
    uint i = globalIndex();
    if (i >= queue.rayCount) return;
    GpuRay ray = raysIn[i];
    GpuHit hit = hits[i];
    if (hit.triangle == NO_HIT) return;
    if (!(max(ray.throughput.r, max(ray.throughput.g, ray.throughput.b)) > 0.0)) return;

    vec3 d = ray.direction.xyz;
    Surface s = surfaceAt(hit, d);
    GpuMaterial m = materials[s.material];
    Rng rng = rngCreate(jobSeed(), passIndex(), ray.meta.x, PHOTON_STREAM + 1u + ray.meta.y);
    vec3 baseColor = baseColorAt(s);
    vec3 power = ray.throughput.rgb;
    SpecularBounce bounce = scatterSpecular(s, m, d, baseColor, rng, sceneScale());
    if (bounce.specular) {
        continuePhoton(ray, bounce.origin, bounce.direction, power * bounce.weight, ray.meta.z);
        return;
    }
    // Diffuse: store, then survive with probability max(albedo) (Russian roulette),
    // which keeps the expected power of the continuing photon equal to power * albedo.
    storePhoton(ray, s.position);
    if (u_storeMode == 2u) return;  // beyond a diffuse hit no path is caustic
    float survive = min(1.0, max(baseColor.r, max(baseColor.g, baseColor.b)));
    if (!(rngNext(rng) < survive)) return;
    vec3 w = sampleCosineHemisphere(s.shadingNormal, rngNext2(rng));
    if (dot(w, s.geometricNormal) <= 0.0) return;  // below the real surface: absorbed
    continuePhoton(ray, offsetRayOrigin(s.position, s.geometricNormal, sceneScale()), w,
                   power * baseColor / survive, 0u);
}
