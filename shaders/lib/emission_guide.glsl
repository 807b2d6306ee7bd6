// Sampling an emission guide (shared/emission_guide.h): a cell by its cdf, a point
// uniformly inside it; the density is the pdf on the unit square, which the photon's
// flux is divided by.
#ifndef PF_LIB_EMISSION_GUIDE_GLSL
#define PF_LIB_EMISSION_GUIDE_GLSL

#include "shared/bindings.h"
#include "shared/emission_guide.h"

layout(std430, binding = BINDING_GUIDE_TABLE) readonly restrict buffer GuideTable { vec2 guideTable[]; };

// Moves u (uniform on the unit square) into a cell of guide `guide`: u.x picks the cell
// by its cdf, and what is left of u.x inside the cell's share of the cdf, with u.y,
// places the point inside it, so that stratified numbers stay stratified
// (lib/photon_sequence.glsl). Returns the density there and the cell.
float guideWarp(uint guide, inout vec2 u, out uint cell) {
    uint base = guide * uint(EMISSION_GUIDE_CELLS);
    float pick = u.x;
    uint lo = 0u, hi = uint(EMISSION_GUIDE_CELLS) - 1u;
    while (lo < hi) {  // the first cell whose inclusive cdf exceeds pick
        uint mid = (lo + hi) >> 1;
        if (guideTable[base + mid].x > pick) hi = mid;
        else lo = mid + 1u;
    }
    cell = lo;
    float below = cell > 0u ? guideTable[base + cell - 1u].x : 0.0;
    float share = guideTable[base + cell].x - below;
    u.x = share > 0.0 ? clamp((pick - below) / share, 0.0, 1.0 - 1.0 / 16777216.0) : 0.5;
    const float res = float(EMISSION_GUIDE_RES);
    u = min((vec2(float(cell % uint(EMISSION_GUIDE_RES)), float(cell / uint(EMISSION_GUIDE_RES))) + u) / res,
            vec2(1.0 - 1.0 / 16777216.0));
    return guideTable[base + cell].y;
}

#endif
