// k-nearest-neighbour search in the photon grid: the kNN-grid of Purcell et al. 2003,
// §2.3 (a variant of Elias's algorithm). From the query's cell the search visits
// concentric shells of cells (shell s = cells at Chebyshev distance s from the
// query's cell) and keeps the k nearest accepted photons within maxRadius in a
// max-heap, knnDist2/knnIndex below. It stops when
//   - the heap is full and no unvisited cell can hold a photon nearer than the
//     current k-th (lower bound of the next shell >= k-th distance), or
//   - the next shell lies beyond maxRadius, or the grid is exhausted, or
//   - a budget ran out: KNN_MAX_EXAMINED photons read or KNN_MAX_CELLS cells
//     visited per query. Then `truncated` is set and the result is approximate
//     (the photons already found are kept). This bounds the work of every query,
//     even when one cell holds all photons or the grid is empty and huge.
// The gather does not spend its budget on one crowded cell: a cell holding more than
// an eighth of what the budget has left (KNN_GATHER_CELL_SHARE) is read at a stride m,
// from a random offset in [0, m), and each photon read counts m times, in the flux and
// in the count. Every photon is read with probability 1/m, so the sum stays unbiased
// (more noise, only where a cell is that crowded: a focus seen by a pixel whose SPPM
// radius was set elsewhere, through glass). The offset hashes photonGatherSeed, which
// the caller sets per query and pass, with the cell.
// Inside a shell, cells whose box is farther than the current bound are skipped, so
// the walk only touches cells that overlap the search sphere.
//
// The same walk, with the heap replaced by a running sum, is the fixed-radius
// gather (lib/radiance_estimate.glsl): photonShellWalk(..., gatherAll = true, ...).
//
// Reads: the photon grid of lib/photon_grid.glsl (BINDING_PHOTON_GRID and the
// TEXUNIT_CELL_START, TEXUNIT_CELL_COUNT, TEXUNIT_GRID_PHOTONS textures), which it
// includes.
// Writes: the private arrays knnIndex/knnDist2 (photon indices of lib/photon_grid.glsl and
// squared distances, a max-heap until knnSortByDistance() sorts them) and, for the
// gather, photonGatherFlux/photonGatherConeFlux.
// Photon filter: a photon is accepted when (flags & flagMask) == flagValue and, for
// a non-zero normal n, it arrived from n's side: dot(direction, n) < 0 (stops light
// leaking through thin walls), and it does not lie more than KNN_SURFACE_SLAB x
// maxRadius behind the query's tangent plane (photonOnQuerySurface, shared/bindings.h),
// nor at or beyond a wall the caller loaded (lib/gather_walls.glsl; none by default).
// Ties: of photons at exactly the k-th distance, the walk keeps those it met first.
// llvmpipe's loop limit: Mesa's llvmpipe ends every loop of a shader once the loops of
// one batch of 8 invocations have run 65535 iterations in all (gallivm's
// LP_MAX_TGSI_LOOP_ITERATIONS), silently. The walk notices that it was cut off and
// reports `truncated`; loops after it (sorting, sums) are cut short too. Real GPUs
// have no such limit. On llvmpipe keep KNN_MAX_EXAMINED · 8 well below it for exact
// results in dense regions.
// Limits: k is clamped to KNN_MAX_K (shared/bindings.h); photons must lie inside the
// grid box (every builder clamps them into it); squared distances are
// (dx·dx + dy·dy) + dz·dz, rounded after each operation, as the CPU reference does.
#ifndef PF_LIB_KNN_GLSL
#define PF_LIB_KNN_GLSL

#include "lib/photon_grid.glsl"
#include "lib/gather_walls.glsl"

// Photons read per query before the search gives up (and reports truncation).
#ifndef KNN_MAX_EXAMINED
#define KNN_MAX_EXAMINED KNN_DEFAULT_MAX_EXAMINED
#endif
// Grid cells visited per query before the search gives up (and reports truncation).
#ifndef KNN_MAX_CELLS
#define KNN_MAX_CELLS KNN_DEFAULT_MAX_CELLS
#endif
// A gather reads a cell whole while it holds at most 1/KNN_GATHER_CELL_SHARE of the
// photons its budget has left (and at least KNN_GATHER_LEAST_READ); beyond, at a stride.
#define KNN_GATHER_CELL_SHARE 8u
#define KNN_GATHER_LEAST_READ 64u
// Safety margin, in cells, on cell-box distances, so that a photon that float
// rounding filed into a neighbouring cell is never culled.
#define KNN_CELL_SLACK 1e-3

uint knnIndex[KNN_MAX_K];
float knnDist2[KNN_MAX_K];
// With PHOTON_FLUX_WEIGHT defined (render/estimate.comp with HAS_MICROFACET), each
// photon's flux is multiplied by photonFluxWeight(direction) — a glossy query's BRDF —
// in the gather and in knnRadianceOfFound.
uint photonGatherSeed = 0u;  // gather: per query and pass (subsampled cells' offsets)
vec3 photonGatherFlux;      // gather: sum of Φ_p
vec3 photonGatherConeFlux;  // gather: sum of Φ_p max(1 - d_p / coneRadius, 0)

// `precise` forbids fusing into fma, so every implementation rounds the same five
// operations the same way, and so does the CPU reference.
float photonDistance2(vec3 p, vec3 x) {
    precise vec3 d = p - x;
    precise float d2 = d.x * d.x + d.y * d.y + d.z * d.z;
    return d2;
}

bool photonAccepted(vec4 direction, vec3 n, uint flagMask, uint flagValue) {
    if ((floatBitsToUint(direction.w) & flagMask) != flagValue) return false;
    return all(equal(n, vec3(0.0))) || dot(direction.xyz, n) < 0.0;
}

// Not behind the query's surface (see "Photon filter"): a photon more than `slab`
// behind its tangent plane lies on another surface (the floor beneath a table top).
// hasNormal false: the query takes every photon.
bool photonOnQuerySurface(vec3 p, vec3 x, vec3 n, bool hasNormal, float slab) {
    if (!hasNormal) return true;
    precise float off = dot(p - x, n);
    return off >= -slab;
}

// Squared distance, in cells, from `rel` (grid coordinates) to the box [lo, hi].
float gridBoxDistance2(vec3 rel, vec3 lo, vec3 hi, float slack) {
    vec3 d = max(max(lo - rel, rel - hi) - slack, vec3(0.0));
    return dot(d, d);
}

// Lower bound, in cells, on the distance from `rel` to any cell at Chebyshev distance
// >= s from cc; negative when no such cell is in the grid (the grid is exhausted).
float shellLowerBound(vec3 rel, ivec3 cc, ivec3 dims, int s, float slack) {
    float lb = -1.0;
    for (int a = 0; a < 3; ++a) {
        if (cc[a] - s >= 0) {
            float d = max(rel[a] - float(cc[a] - s + 1) - slack, 0.0);
            lb = lb < 0.0 ? d : min(lb, d);
        }
        if (cc[a] + s < dims[a]) {
            float d = max(float(cc[a] + s) - rel[a] - slack, 0.0);
            lb = lb < 0.0 ? d : min(lb, d);
        }
    }
    return lb;
}

// Levels below the root of a heap of KNN_MAX_K entries: no sift moves more often. The
// heap loops run exactly this often and never break, so compilers unroll them (a
// loop per photon would also cost llvmpipe's loop limit once per photon per loop).
#define KNN_HEAP_DEPTH 6
#if KNN_MAX_K > 127
#error "KNN_HEAP_DEPTH is too small for KNN_MAX_K"
#endif

// Puts (index, d2) at the root of the heap of `size` entries and sifts it down.
void knnSiftDown(uint size, uint index, float d2) {
    uint i = 0u;
    bool placed = false;
    for (int level = 0; level < KNN_HEAP_DEPTH; ++level) {
        uint child = 2u * i + 1u;
        if (placed || child >= size) {
            placed = true;
        } else {
            if (child + 1u < size && knnDist2[child + 1u] > knnDist2[child]) child++;
            if (knnDist2[child] > d2) {
                knnDist2[i] = knnDist2[child];
                knnIndex[i] = knnIndex[child];
                i = child;
            } else {
                placed = true;
            }
        }
    }
    knnDist2[i] = d2;
    knnIndex[i] = index;
}

// Adds a photon to the max-heap of size `count` (< k: grows; == k: replaces the root,
// which the caller has checked is farther than d2).
void knnPush(inout uint count, uint k, uint index, float d2) {
    if (count == k) {
        knnSiftDown(k, index, d2);
        return;
    }
    uint i = count++;
    bool placed = false;
    for (int level = 0; level < KNN_HEAP_DEPTH; ++level) {
        uint parent = (max(i, 1u) - 1u) >> 1;
        if (placed || i == 0u || knnDist2[parent] >= d2) {
            placed = true;
        } else {
            knnDist2[i] = knnDist2[parent];
            knnIndex[i] = knnIndex[parent];
            i = parent;
        }
    }
    knnDist2[i] = d2;
    knnIndex[i] = index;
}

// Heap sort in place: afterwards knnDist2[0..count) ascends.
void knnSortByDistance(uint count) {
    for (uint end = count; end > 1u; --end) {
        uint last = end - 1u;
        float d2 = knnDist2[last];
        uint index = knnIndex[last];
        knnDist2[last] = knnDist2[0];
        knnIndex[last] = knnIndex[0];
        knnSiftDown(last, index, d2);
    }
}

// The search state that the cell visits share.
struct ShellWalk {
    vec3 x;
    vec3 n;
    uint k;
    float maxR2;
    float coneRadius;  // gather: κ r of the cone weight
    uint flagMask;
    uint flagValue;
    bool gatherAll;
    bool hasNormal;   // n != 0: the photon filters apply
    float slab;       // KNN_SURFACE_SLAB x maxRadius
    uint count;
    uint examined;
    uint cells;
    bool truncated;
};

// Photons nearer than this may still change the result.
float walkBound2(ShellWalk w) {
    return (!w.gatherAll && w.count == w.k) ? knnDist2[0] : w.maxR2;
}

bool walkWithin(ShellWalk w, float d2) {
    return (!w.gatherAll && w.count == w.k) ? d2 < knnDist2[0] : d2 <= w.maxR2;
}

// An integer hash (the "lowbias32" finaliser): the offset of a subsampled cell.
uint knnHash(uint x) {
    x ^= x >> 16; x *= 0x7feb352du;
    x ^= x >> 15; x *= 0x846ca68bu;
    return x ^ (x >> 16);
}

// Reads the photons of one cell; false once a budget is spent (truncated).
bool walkVisitCell(inout ShellWalk w, uint key) {
    uint begin = cellStartOf(key);
    uint count = cellCountOf(key);
    if (count == 0u) return true;
    uint left = uint(KNN_MAX_EXAMINED) - w.examined;
    uint stride = 1u, offset = 0u;
    if (w.gatherAll) {
        uint room = max(left / KNN_GATHER_CELL_SHARE, KNN_GATHER_LEAST_READ);
        if (count > room) {
            stride = (count + room - 1u) / room;
            offset = knnHash(photonGatherSeed ^ (key * 0x9e3779b9u)) % stride;
        }
    }
    uint reads = (count - offset + stride - 1u) / stride;
    uint take = min(reads, left);
    w.examined += take;
    for (uint j = 0u; j < take; ++j) {
        uint i = begin + offset + j * stride;
        float d2 = photonDistance2(gridPhotonPosition(i), w.x);
        if (!walkWithin(w, d2)) continue;
        vec4 direction = gridPhotonDirection(i);
        if (!photonAccepted(direction, w.n, w.flagMask, w.flagValue)) continue;
        vec3 position = gridPhotonPosition(i);
        if (!photonOnQuerySurface(position, w.x, w.n, w.hasNormal, w.slab)) continue;
        if (!photonBeforeWalls(position, w.x)) continue;
        if (w.gatherAll) {
            vec3 flux = gridPhotonPower(i) * float(stride);
#ifdef PHOTON_FLUX_WEIGHT
            flux *= photonFluxWeight(direction.xyz);
#endif
            photonGatherFlux += flux;
            photonGatherConeFlux += flux * max(1.0 - sqrt(d2) / w.coneRadius, 0.0);
            w.count += stride;
        } else {
            knnPush(w.count, w.k, i, d2);
        }
    }
    if (take < reads) w.truncated = true;
    return !w.truncated;
}

// Visits the cells of shell s around cc that overlap the bounding cube of the current
// search sphere; false once a budget is spent.
bool walkShell(inout ShellWalk w, vec3 rel, ivec3 cc, int s, float slack) {
    GpuPhotonGrid g = photonGrid;
    ivec3 top = ivec3(g.dims.xyz) - 1;
    float cell2 = g.origin.w * g.origin.w;
    float r = sqrt(walkBound2(w)) / g.origin.w + slack;
    ivec3 lo = max(cc - s, ivec3(clamp(floor(rel - r), vec3(0.0), vec3(top))));
    ivec3 hi = min(cc + s, ivec3(clamp(floor(rel + r), vec3(0.0), vec3(top))));
    for (int z = lo.z; z <= hi.z; ++z) {
        for (int y = lo.y; y <= hi.y; ++y) {
            // Rows on a z or y face of the shell are whole; others hold two cells.
            bool face = abs(z - cc.z) == s || abs(y - cc.y) == s;
            int x0 = face ? lo.x : cc.x - s;
            int x1 = face ? hi.x : cc.x + s;
            int step = face ? 1 : 2 * s;
            for (int x = x0; x <= x1; x += step) {
                if (x < lo.x || x > hi.x) continue;
                if (++w.cells > uint(KNN_MAX_CELLS)) {
                    w.truncated = true;
                    return false;
                }
                ivec3 c = ivec3(x, y, z);
                float d2 = gridBoxDistance2(rel, vec3(c), vec3(c + 1), slack) * cell2;
                if (!walkWithin(w, d2)) continue;
                if (!walkVisitCell(w, photonCellKey(g, c))) return false;
            }
        }
    }
    return true;
}

// The shell walk of the kNN search (gatherAll = false: heap of the k nearest) and of
// the fixed-radius gather (gatherAll = true: every accepted photon within maxRadius
// is summed, k is ignored, coneRadius scales the cone weight). Returns the number of
// photons found.
uint photonShellWalk(vec3 x, vec3 n, uint k, float maxRadius, uint flagMask,
                     uint flagValue, bool gatherAll, float coneRadius,
                     out bool truncated) {
    photonGatherFlux = vec3(0.0);
    photonGatherConeFlux = vec3(0.0);
    truncated = false;
    GpuPhotonGrid g = photonGrid;
    k = min(k, uint(KNN_MAX_K));
    bool nothing = (!gatherAll && k == 0u) || !(maxRadius > 0.0) || any(isnan(x));
    if (nothing || g.dims.w == 0u) return 0u;
    ShellWalk w = ShellWalk(x, n, k, maxRadius * maxRadius, coneRadius, flagMask, flagValue, gatherAll,
                            !all(equal(n, vec3(0.0))), KNN_SURFACE_SLAB * maxRadius, 0u, 0u, 0u, false);
    float cell2 = g.origin.w * g.origin.w;
    ivec3 dims = ivec3(g.dims.xyz);
    vec3 rel = (x - g.origin.xyz) / g.origin.w;
    float slack = KNN_CELL_SLACK + 1e-6 * max(abs(rel.x), max(abs(rel.y), abs(rel.z)));
    // A query outside the grid starts from the nearest cell; nothing is nearer to it
    // than the grid box.
    ivec3 cc = ivec3(clamp(floor(rel), vec3(0.0), vec3(dims - 1)));
    float box2 = gridBoxDistance2(rel, vec3(0.0), vec3(dims), slack) * cell2;
    // Every way out of this loop but llvmpipe's limit sets `finished` (see
    // "llvmpipe's loop limit" above): shell lastShell is past the grid, so the loop
    // condition never ends a walk, but it keeps the compiler from proving `finished`.
    int lastShell = max(dims.x, max(dims.y, dims.z));
    bool finished = false;
    for (int s = 0; s <= lastShell; ++s) {
        float lb = s == 0 ? 0.0 : shellLowerBound(rel, cc, dims, s, slack);
        // Done when the grid is exhausted or nothing beyond shell s can be nearer.
        if (lb < 0.0 || !walkWithin(w, max(lb * lb * cell2, box2))) {
            finished = true;
            break;
        }
        if (!walkShell(w, rel, cc, s, slack)) {
            finished = true;  // a budget is spent; w.truncated says so
            break;
        }
    }
    truncated = w.truncated || !finished;
    return w.count;
}

// The k nearest accepted photons within maxRadius of x, in knnIndex/knnDist2 (a
// max-heap; knnSortByDistance() orders them). Returns how many were found (<= k).
// radius2 is the squared radius of the ball the result describes: the k-th distance
// when k were found, else maxRadius² (the whole ball was searched). truncated: a
// budget ran out (KNN_MAX_EXAMINED / KNN_MAX_CELLS), the result is approximate.
uint knnSearch(vec3 x, vec3 n, uint k, float maxRadius, uint flagMask, uint flagValue,
               out float radius2, out bool truncated) {
    uint count = photonShellWalk(x, n, k, maxRadius, flagMask, flagValue, false, 1.0,
                                 truncated);
    bool full = count > 0u && count == min(k, uint(KNN_MAX_K));
    radius2 = full ? knnDist2[0] : maxRadius * maxRadius;
    return count;
}

// Unfiltered search: every photon counts.
uint knnSearch(vec3 x, uint k, float maxRadius, out float radius2) {
    bool truncated;
    return knnSearch(x, vec3(0.0), k, maxRadius, 0u, 0u, radius2, truncated);
}

#endif
