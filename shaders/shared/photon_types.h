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
    vec4 position;   // xyz world position, w unused
    vec4 power;      // rgb flux in W, w unused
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
PF_STRUCT(GpuEstimateQuery) {
    vec4 position;  // xyz, w unused
    vec4 normal;    // xyz shading normal on the side the ray came from, w unused
    vec4 weight;    // rgb path throughput x albedo (the estimate adds 1/pi and flux/area)
    uvec4 meta;     // x radiance slot, y ESTIMATE_* bits, zw unused
};

// Counters of the photon tracer (one instance, BINDING_PHOTON_COUNTERS).
PF_STRUCT(GpuPhotonCounters) {
    uint caustic;         // photons stored in the caustic buffer
    uint global;          // photons stored in the global buffer
    uint causticDropped;  // stores refused: caustic buffer full
    uint globalDropped;   // stores refused: global buffer full
};

PF_SHARED_END

#endif
