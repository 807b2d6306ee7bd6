// Bitonic build, step 3: per grid cell, a binary search of the sorted keys for
// the cell's first photon and for the first photon past it (Purcell et al. 2003,
// §2.2.1: "a binary search for each cell's first photon"), giving cellStart and
// cellCount. Empty cells get cellStart = 0, as buildPhotonGridReference() does.
// In:  BINDING_BUILD_SCRATCH0 (uvec2 pairs sorted by key, first u_count real).
// Out: BINDING_CELL_START, BINDING_CELL_COUNT (uint per cell, u_cells of them).
// Limits: O(log2 u_count) reads per cell; cells up to 2^32 - 2.
#include "lib/dispatch.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_BUILD_SCRATCH0) readonly buffer Pairs { uvec2 pairs[]; };
layout(std430, binding = BINDING_CELL_START) writeonly buffer CellStart { uint cellStart[]; };
layout(std430, binding = BINDING_CELL_COUNT) writeonly buffer CellCount { uint cellCount[]; };

uniform uint u_count;
uniform uint u_cells;

// The first index in [0, u_count) whose key is >= key (u_count when none is).
uint lowerBound(uint key) {
    uint lo = 0u;
    uint hi = u_count;
    while (lo < hi) {
        uint mid = lo + ((hi - lo) >> 1);
        if (pairs[mid].x < key) lo = mid + 1u;
        else hi = mid;
    }
    return lo;
}

void main() {
    uint cell = globalIndex();
    if (cell >= u_cells) return;
    uint first = lowerBound(cell);
    uint count = lowerBound(cell + 1u) - first;
    cellStart[cell] = count == 0u ? 0u : first;
    cellCount[cell] = count;
}
