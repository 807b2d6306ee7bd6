// std430 structs of the photon map (Purcell et al. 2003, §2.1–2.3), shared by the
// photon tracer, the three grid builders and the radiance estimate.
#ifndef PF_SHARED_PHOTON_TYPES_H
#define PF_SHARED_PHOTON_TYPES_H

#include "shared/prelude.h"

#define PHOTON_FLAG_CAUSTIC 1u  // light -> specular+ -> this diffuse hit
#define PHOTON_FLAG_DIRECT 2u   // the first hit after leaving the light (direct light)

PF_SHARED_BEGIN

// A stored photon, 48 bytes.
PF_STRUCT(GpuPhoton) {
    vec4 position;   // xyz world position, w = uintBitsToFloat(PHOTON_WORD_MARK | side
                     // bits of the surface it landed on: lib/view_occupancy.glsl)
    vec4 power;      // rgb flux in W, w = uintBitsToFloat(PHOTON_WORD_MARK | its tag:
                     // the emission guide cell that emitted it, shared/emission_guide.h)
    vec4 direction;  // xyz unit direction the photon travelled (into the surface),
                     // w = uintBitsToFloat(PHOTON_FLAG_* bits)
};

// The uniform grid over the photons. Cell of position p:
//   c = clamp(ivec3(floor((p - origin.xyz) / origin.w)), 0, dims.xyz - 1)
//   key = c.x + dims.x * (c.y + dims.y * c.z)
// Every builder produces, per cell key, a range [cellStart[key], cellStart[key] +
// cellCount[key]) of the built photon array.
PF_STRUCT(GpuPhotonGrid) {
    vec4 origin;   // xyz minimum corner, w = cell size (cubic cells)
    uvec4 dims;    // xyz cells per axis, w = total cells
    uvec4 counts;  // x photons given, y photons stored, z dropped (stencil overflow),
                   // w slots per cell (stencil routing; 0 for exact builders)
};

// A diffuse eye-path hit waiting for its photon-map estimates (shade appends it; the
// estimate pass of each map adds weight * L_map to the radiance slot).
#define ESTIMATE_CAUSTIC 1u  // query the caustic map
#define ESTIMATE_GLOBAL 2u   // query the global map
#define ESTIMATE_BSDF 4u     // glossy: weigh each photon by the BRDF (outgoing, brdf*)
// The eye's first hit, on a Lambertian surface: a caustic there is also reached by
// connecting the caustic photons to the camera (photons/camera_connect.comp), and the
// merge takes its weight (lib/camera_connection.glsl).
#define ESTIMATE_PRIMARY 8u
PF_STRUCT(GpuEstimateQuery) {
    vec4 position;  // xyz, w how far a kNN or fixed-radius gather may reach: the distance
                    // to a cover straight above (lib/gather_radius.glsl), at most the
                    // pass's largest such radius
    vec4 normal;    // xyz shading normal on the side the ray came from, w unused
    vec4 weight;    // rgb path throughput x albedo (the estimate adds 1/pi and flux/area);
                    // with ESTIMATE_BSDF the throughput alone (each photon adds pi f)
    uvec4 meta;     // x radiance slot, y ESTIMATE_* bits, z pixel, w slot layer
                    // (0: the eye hit, j + 1: final-gather ray j)
    vec4 outgoing;  // ESTIMATE_BSDF: xyz unit direction to the eye, w roughness
    vec4 brdfBase;  // ESTIMATE_BSDF: rgb baseColor, w metallic (of the opaque BRDF)
    vec4 brdfLayer; // ESTIMATE_BSDF: rgb dielectric F0, w specular weight
    uvec4 wallNormals;  // walls beside the query (lib/gather_walls.glsl): octahedral
                        // unit normals from the query toward each wall's plane
    vec4 wallDistances; // the distance to each wall's plane; 0: no wall
};

// Per-pixel statistics of stochastic progressive photon mapping (Hachisuka & Jensen
// 2009, §4), one per (map, slot layer, pixel), resident on the device for the whole
// render. After each photon pass, with M photons found within R this pass:
//   N' = N + alpha M,  R' = R sqrt(N' / (N + M)),  tau' = (tau + Phi) R'^2 / R^2
// R = 0 means "not seeded yet": the first radius is the distance of the k-th nearest
// photon (the local density), not a scene-wide value.
PF_STRUCT(GpuSppmPixel) {
    vec4 tau;    // rgb tau: flux gathered so far, scaled to the current radius; w radius R
    vec4 count;  // x N (alpha-weighted photon count), y photons found in all passes,
                 // z passes that found photons, w seeding searches that found nothing
                 // (while R = 0; render/estimate.comp backs off after a few)
};

// A caustic photon on a Lambertian surface, kept for its connection to the camera
// (photons/camera_connect.comp projects it with the pass's camera), 64 bytes.
PF_STRUCT(GpuLightVertex) {
    vec4 position;  // xyz where the photon landed, w unused
    vec4 origin;    // xyz the shadow ray's start (offset off the surface), w unused
    vec4 normal;    // xyz shading normal on the side the photon came from, w unused
    vec4 value;     // rgb flux x albedo / pi (what p_eye turns into the pixel's value),
                    // w unused
};
// The light-vertex buffer's header before its GpuLightVertex array.
PF_STRUCT(GpuLightVertexCount) {
    uint count;    // vertices recorded (may exceed the capacity)
    uint dropped;  // refused: the buffer was full
    uint pad0;
    uint pad1;
};

// Counters of the photon tracer (one instance, BINDING_PHOTON_COUNTERS), with the
// bounding box of each buffer's stored photons, so that a map's grid spans its photons
// and not the scene (caustic photons gather on a small part of it). Bounds are
// float bits made order-preserving as uints (photonOrderedBits in photon_scatter.comp;
// the host decodes them), starting at the empty box (min 0xffffffff, max 0).
PF_STRUCT(GpuPhotonCounters) {
    uint caustic;         // photons stored in the caustic buffer
    uint global;          // photons stored in the global buffer
    uint causticDropped;  // stores refused: caustic buffer full
    uint globalDropped;   // stores refused: global buffer full
    uvec4 causticMin;     // xyz ordered bits, w unused
    uvec4 causticMax;
    uvec4 globalMin;
    uvec4 globalMax;
};

PF_SHARED_END

#endif
