// Photon emission for one wave (Purcell et al. 2003, §2.1): photon u_firstPhoton + i
// leaves a light chosen by power, as a ray in the wavefront queue whose throughput
// is the photon's flux.
// A guided light (GpuLight.meta.w != 0, with HAS_EMISSION_GUIDE) places its photon
// by its emission guide instead of uniformly (lib/emission_guide.glsl), and the flux is
// divided by the guide's density, so every photon still carries its share on average.
// A sun with light portals (lib/light_emission.glsl, emitThroughPortals) keeps its guide,
// which then learns over the portals instead of the scene's disc: the same two numbers
// place the photon, now on the openings. The portals take the photons off the outside
// of the walls — all of them, where the guide alone keeps its uniform 30 % over the
// whole disc (mostly outside) and must first learn where the window is — and the guide
// is left to favour the parts of the opening whose light reaches what the camera sees
// (it stays near uniform where all of it does). Aimed caustic photons are not sent
// through the portals: they leave a disc around the mirrors' and glass' bounding
// sphere, already small, and are traced from outside like the others.
//   in:  LIGHTS, TRIANGLES, FrameBlock (seed, pass), GUIDE_TABLE
//   out: RAYS_IN[i]; meta = (photon index, bounces 0, PATH_SPECULAR_ONLY, photon tag)
#define WAVEFRONT_RAYS
#include "lib/dispatch.glsl"
#include "lib/frame.glsl"
#include "lib/rng.glsl"
#include "lib/wavefront.glsl"
#include "lib/light_emission.glsl"
#include "lib/photon_sequence.glsl"
#ifndef HAS_EMISSION_GUIDE
#define HAS_EMISSION_GUIDE 0
#endif
#if HAS_EMISSION_GUIDE
#include "lib/emission_guide.glsl"
#endif

layout(local_size_x = WORKGROUP_SIZE) in;

uniform uint u_firstPhoton;
uniform uint u_waveCount;
uniform float u_photonsThisPass;  // all waves together: each photon's share of the power
uniform uint u_targeted;          // 1: caustic photons aimed at the specular bounding sphere
uniform vec4 u_target;            // xyz centre, w radius of that sphere
// Lights whose ordinal (GpuLight.meta.w) is at most this use their guides: the suns, or
// every punctual light (emissionGuide = all); aimed photons' guides follow the regular ones.
uniform uint u_guidedLights;

// Random streams of photons are kept apart from the eye paths' (rngCreate's last
// argument) by this offset on the bounce number.
const uint PHOTON_STREAM = 0x10000u;
const uint PATH_SPECULAR_ONLY = 1u;

void main() {
    uint i = globalIndex();
    if (i >= u_waveCount) return;
    uint photon = u_firstPhoton + i;
    // Targeted photons draw from their own streams (photon indices offset by 2^31).
    photon += u_targeted != 0u ? 0x80000000u : 0u;
    Rng rng = rngCreate(jobSeed(), passIndex(), photon, PHOTON_STREAM);
    float u = rngNext(rng);
    // The numbers that place the photon are the pass's stratified ones (photon index
    // within the pass and kind: lib/photon_sequence.glsl).
    uint sequence = sequenceSeed(jobSeed(), passIndex(), u_targeted, 0u);
    uint point = sequenceIndex(u_firstPhoton + i, sequence);
    vec2 u2 = sequencePairAt(point, sequence, PHOTON_SEQUENCE_POSITION);
    vec2 u3 = sequencePairAt(point, sequence, PHOTON_SEQUENCE_DIRECTION);
    // The guide warps the numbers that place the photon (u2: a point light's or a spot's
    // direction, the point on a sun's disc), keeping them stratified.
    GpuLight light = lightAt(selectLight(u, frame.counts.y));
    uint tag = 0u;
    float density = 1.0;
#if HAS_EMISSION_GUIDE
    if (light.meta.w != 0u && light.meta.w <= u_guidedLights) {
        uint guide = light.meta.w - 1u + (u_targeted != 0u ? u_guidedLights : 0u);
        uint cell;
        density = guideWarp(guide, u2, cell);
        tag = ((guide + 1u) << PHOTON_TAG_CELL_BITS) | cell;
    }
#endif
    vec3 center = 0.5 * (frame.sceneBoundsMin.xyz + frame.sceneBoundsMax.xyz);
    EmittedPhoton e = u_targeted != 0u
                          ? emitTargetedPhoton(light, u2, u3, u_photonsThisPass, u_target.xyz,
                                               u_target.w, frame.sceneBoundsMax.w)
                          : emitPhoton(light, u2, u3, u_photonsThisPass, center,
                                       frame.sceneBoundsMax.w);
    GpuRay ray;
    ray.origin = vec4(e.origin, 0.0);
    ray.direction = vec4(e.direction, 0.0);
    // An invalid sample (degenerate light) carries no power and is dropped by scatter.
    ray.throughput = vec4(e.valid && density > 0.0 ? e.power / density : vec3(0.0), 0.0);
    ray.meta = uvec4(photon, 0u, PATH_SPECULAR_ONLY, tag);
    raysIn[i] = ray;
}
