// The cell of a photon position in the uniform grid (shared/photon_types.h), the key
// math every builder and the estimate share. Kept apart from lib/photon_grid.glsl,
// which declares the built map's buffers read-only, so that builders that write those
// buffers can declare their own blocks and still compute identical keys. The C++
// twin is photonCellKey() in worker/photons/photon_grid.cpp.
#ifndef PF_LIB_PHOTON_CELL_GLSL
#define PF_LIB_PHOTON_CELL_GLSL

#include "shared/photon_types.h"

// Integer cell coordinates of p, clamped into the grid (NaN goes to cell 0).
ivec3 photonCell(GpuPhotonGrid g, vec3 p) {
    vec3 rel = (p - g.origin.xyz) / g.origin.w;
    // Clamp in float so the int conversion is always in range; NaN/Inf -> cell 0.
    vec3 f = clamp(floor(rel), vec3(0.0), vec3(g.dims.xyz) - 1.0);
    bvec3 bad = bvec3(uvec3(isnan(rel)) | uvec3(isinf(rel)));
    return ivec3(mix(f, vec3(0.0), bad));
}

uint photonCellKey(GpuPhotonGrid g, ivec3 c) {
    return uint(c.x) + g.dims.x * (uint(c.y) + g.dims.y * uint(c.z));
}

// The key of position p: photonCellKey(g, photonCell(g, p)).
uint photonKeyOf(GpuPhotonGrid g, vec3 p) {
    return photonCellKey(g, photonCell(g, p));
}

#endif
