// Counting build, step 2 of 3: the exclusive prefix sum of the cell counts,
// sums[i] = values[0] + ... + values[i-1], which is each cell's first photon.
// Work-efficient (Blelloch 1990) and multi-level: a block of SCAN_BLOCK =
// WORKGROUP_SIZE * SCAN_PER_THREAD values is scanned per work group (each thread
// scans SCAN_PER_THREAD values serially, then a Blelloch up-sweep/down-sweep over
// the WORKGROUP_SIZE thread totals in shared memory), each block's total goes to
// blockSums; the C++ (grid_scan_pass.cpp) scans those recursively and runs this
// file again with SCAN_ADD to add each block's offset back.
// In:  BINDING_BUILD_SCRATCH0 (uint values[u_count]).
// Out: BINDING_BUILD_SCRATCH1 (uint sums[u_count]);
//      BINDING_BUILD_SCRATCH2: without SCAN_ADD, block totals out (one per block);
//      with SCAN_ADD, the scanned block totals in.
// u_zeroEmpty = 1 writes 0 where values[i] == 0 (the reference map's convention for
// empty cells); it is set only on the last write of the top level's sums.
// Limits: sums wrap at 2^32; blocks are indexed over the x/y wrap of the dispatch.
#include "lib/dispatch.glsl"
#include "shared/photon_build.h"

layout(local_size_x = WORKGROUP_SIZE) in;

#define SCAN_BLOCK (WORKGROUP_SIZE * SCAN_PER_THREAD)

layout(std430, binding = BINDING_BUILD_SCRATCH0) readonly buffer Values { uint values[]; };
layout(std430, binding = BINDING_BUILD_SCRATCH1) buffer Sums { uint sums[]; };
layout(std430, binding = BINDING_BUILD_SCRATCH2) buffer BlockSums { uint blockSums[]; };

uniform uint u_count;
uniform uint u_zeroEmpty;

uint blockIndex() { return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x; }

uint finalValue(uint index, uint sum) {
    return (u_zeroEmpty != 0u && values[index] == 0u) ? 0u : sum;
}

#ifdef SCAN_ADD

void main() {
    uint base = blockIndex() * SCAN_BLOCK;
    if (base >= u_count) return;  // groups past the last block (the dispatch's y wrap)
    uint offset = blockSums[blockIndex()];
    for (uint k = 0u; k < SCAN_PER_THREAD; ++k) {
        uint i = base + k * WORKGROUP_SIZE + gl_LocalInvocationID.x;
        if (i < u_count) sums[i] = finalValue(i, sums[i] + offset);
    }
}

#else

shared uint s_items[SCAN_BLOCK];
shared uint s_partial[WORKGROUP_SIZE];
shared uint s_total;

// Exclusive Blelloch scan of s_partial in place; the sum of all goes to s_total.
void scanPartials(uint t) {
    uint offset = 1u;
    for (uint d = WORKGROUP_SIZE >> 1; d > 0u; d >>= 1) {
        barrier();
        if (t < d) {
            uint a = offset * (2u * t + 1u) - 1u;
            s_partial[a + offset] += s_partial[a];
        }
        offset <<= 1;
    }
    barrier();
    if (t == 0u) {
        s_total = s_partial[WORKGROUP_SIZE - 1u];
        s_partial[WORKGROUP_SIZE - 1u] = 0u;
    }
    for (uint d = 1u; d < WORKGROUP_SIZE; d <<= 1) {
        offset >>= 1;
        barrier();
        if (t < d) {
            uint a = offset * (2u * t + 1u) - 1u;
            uint left = s_partial[a];
            s_partial[a] = s_partial[a + offset];
            s_partial[a + offset] += left;
        }
    }
    barrier();
}

void main() {
    uint t = gl_LocalInvocationID.x;
    uint base = blockIndex() * SCAN_BLOCK;
    if (base >= u_count) return;  // uniform per group, so no barrier is skipped by part of it

    // Load the block, coalesced; past the end counts as 0.
    for (uint k = 0u; k < SCAN_PER_THREAD; ++k) {
        uint i = base + k * WORKGROUP_SIZE + t;
        s_items[k * WORKGROUP_SIZE + t] = i < u_count ? values[i] : 0u;
    }
    barrier();

    // Each thread scans its SCAN_PER_THREAD consecutive values serially.
    uint running = 0u;
    for (uint k = 0u; k < SCAN_PER_THREAD; ++k) {
        uint v = s_items[t * SCAN_PER_THREAD + k];
        s_items[t * SCAN_PER_THREAD + k] = running;
        running += v;
    }
    s_partial[t] = running;

    scanPartials(t);

    // Add the thread's offset, then store coalesced.
    for (uint k = 0u; k < SCAN_PER_THREAD; ++k) s_items[t * SCAN_PER_THREAD + k] += s_partial[t];
    barrier();
    for (uint k = 0u; k < SCAN_PER_THREAD; ++k) {
        uint i = base + k * WORKGROUP_SIZE + t;
        if (i < u_count) sums[i] = finalValue(i, s_items[k * WORKGROUP_SIZE + t]);
    }
    if (t == 0u) blockSums[blockIndex()] = s_total;
}

#endif
