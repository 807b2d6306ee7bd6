// Sampling an emission guide (shared/emission_guide.h): a cell by its cdf, a point
// uniformly inside it; the density is the pdf on the unit square, which the photon's
// flux is divided by.
#ifndef PF_LIB_EMISSION_GUIDE_GLSL
#define PF_LIB_EMISSION_GUIDE_GLSL

#include "shared/bindings.h"
#include "shared/emission_guide.h"

layout(std430, binding = BINDING_GUIDE_TABLE) readonly restrict buffer GuideTable { vec2 guideTable[]; };

// Moves u (uniform on the unit square) into the cell `pick` selects from guide
// `guide`'s cdf; returns the density there and the cell.
float guideWarp(uint guide, float pick, inout vec2 u, out uint cell) {
    uint base = guide * uint(EMISSION_GUIDE_CELLS);
    uint lo = 0u, hi = uint(EMISSION_GUIDE_CELLS) - 1u;
    while (lo < hi) {  // the first cell whose inclusive cdf exceeds pick
        uint mid = (lo + hi) >> 1;
        if (guideTable[base + mid].x > pick) hi = mid;
        else lo = mid + 1u;
    }
    cell = lo;
    const float res = float(EMISSION_GUIDE_RES);
    u = min((vec2(float(cell % uint(EMISSION_GUIDE_RES)), float(cell / uint(EMISSION_GUIDE_RES))) + u) / res,
            vec2(1.0 - 1.0 / 16777216.0));
    return guideTable[base + cell].y;
}

#endif
