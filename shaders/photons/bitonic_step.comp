// Bitonic build, step 2: the bitonic merge sort of the (key, index) pairs
// (Batcher 1968; Purcell et al. 2003, §2.2.1, one compare-exchange stage per pass).
// For merge size k and distance j, element lo (bit j clear) is compared with
// lo + j and the pair ordered ascending when (lo & k) == 0, descending otherwise;
// the C++ (bitonic_sort_pass.cpp) runs k = 2, 4, ..., n and j = k/2, ..., 1.
// Default: one stage (u_k, u_j) per dispatch, one thread per compare-exchange, the
// paper's log2(n)(log2(n)+1)/2 passes.
// BITONIC_LOCAL: the stages with j < BITONIC_BLOCK run in shared memory, a block
// of BITONIC_BLOCK pairs (shared/photon_build.h) per work group: with u_k == 0 every stage of
// k = 2 .. BITONIC_BLOCK (the first sort of each block), otherwise stages
// j = BITONIC_BLOCK/2 .. 1 of merge size u_k.
// In/out: BINDING_BUILD_SCRATCH0 (uvec2 pairs[n], n a power of two, and with
// BITONIC_LOCAL a multiple of BITONIC_BLOCK).
// Limits: n <= 2^31.
#include "lib/dispatch.glsl"
#include "shared/photon_build.h"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_BUILD_SCRATCH0) buffer Pairs { uvec2 pairs[]; };

uniform uint u_k;
uniform uint u_j;
uniform uint u_pairs;  // n / 2: compare-exchanges per stage

bool greater(uvec2 a, uvec2 b) { return a.x > b.x || (a.x == b.x && a.y > b.y); }

// The first index of compare-exchange i of a stage at distance j.
uint lowIndex(uint i, uint j) { return ((i & ~(j - 1u)) << 1) | (i & (j - 1u)); }

#ifdef BITONIC_LOCAL

shared uvec2 s_pairs[BITONIC_BLOCK];

uint blockIndex() { return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x; }

void main() {
    uint t = gl_LocalInvocationID.x;
    uint base = blockIndex() * BITONIC_BLOCK;
    if (base >= 2u * u_pairs) return;  // groups past the end (the dispatch's y wrap)
    for (uint e = t; e < BITONIC_BLOCK; e += WORKGROUP_SIZE) s_pairs[e] = pairs[base + e];

    uint kFirst = u_k == 0u ? 2u : u_k;
    uint kLast = u_k == 0u ? uint(BITONIC_BLOCK) : u_k;
    for (uint k = kFirst; k <= kLast; k <<= 1) {
        for (uint j = min(k, uint(BITONIC_BLOCK)) >> 1; j > 0u; j >>= 1) {
            barrier();
            for (uint i = t; i < BITONIC_BLOCK / 2; i += WORKGROUP_SIZE) {
                uint lo = lowIndex(i, j);
                uvec2 a = s_pairs[lo];
                uvec2 b = s_pairs[lo + j];
                bool swap = greater(a, b) == (((base + lo) & k) == 0u);
                s_pairs[lo] = swap ? b : a;
                s_pairs[lo + j] = swap ? a : b;
            }
        }
    }
    barrier();
    for (uint e = t; e < BITONIC_BLOCK; e += WORKGROUP_SIZE) pairs[base + e] = s_pairs[e];
}

#else

void main() {
    uint i = globalIndex();
    if (i >= u_pairs) return;
    uint lo = lowIndex(i, u_j);
    uvec2 a = pairs[lo];
    uvec2 b = pairs[lo + u_j];
    bool ascending = (lo & u_k) == 0u;
    if (greater(a, b) == ascending) {
        pairs[lo] = b;
        pairs[lo + u_j] = a;
    }
}

#endif
