// Photon-map radiance estimates for the diffuse and glossy hits shade queued (Purcell et al.
// 2003, §2.3), one map per dispatch: the map bound to the photon-grid bindings is
// the caustic or the global one (u_mapBit), each with its own k or radius.
//   in:  ESTIMATE_QUERIES[0 .. queue.estimateCount), photon grid buffers
//   out: PASS_RADIANCE[slot] += weight * L_map, STATS.truncatedSearches, VIEW_OCCUPANCY
//        (HAS_VIEW_OCCUPANCY and u_markView: the query's side bits in its voxel),
//        STATS.causticEstimatesLit (caustic-map queries with light: render/photon_budget.h)
//   in/out (ESTIMATOR 2): SPPM_PIXELS[u_sppmBase + layer * u_pixelCount + pixel - u_firstPixel],
//        SPPM_RADII[u_radiusBase + bin] += 1 for the radius each query leaves behind
// ESTIMATOR: 0 = k nearest within u_radius (kNN-grid), 1 = every photon within
// u_radius (fixed radius; progressive mode shrinks u_radius every pass), both radii
// stopped under covers (the query's position.w, which shade traced with
// lib/gather_radius.glsl), 2 = stochastic
// progressive photon mapping (Hachisuka & Jensen 2009): every photon within the
// pixel's own radius R, whose statistics (GpuSppmPixel) are updated here, right
// after the gather, because each (map, layer, pixel) has exactly one query a pass.
//
// SPPM in the image sums. The paper's pixel value after n passes is
// tau_n / (n pi R_n^2). Its update tau' = (tau + Phi) R'^2 / R^2 gives
// tau_n / R_n^2 = sum_i Phi_i / R_(i-1)^2, so that value is the mean over passes of
// Phi_i / (pi R_(i-1)^2): this pass's density estimate with the pixel's radius
// before the update. That is what this pass adds to PASS_RADIANCE, so the even/odd
// sums, the resolve and the reference-free error estimate work unchanged; tau is
// kept in the statistics for inspection and tests.
// First radius: while R = 0 the pixel's radius is the distance of the k-th nearest
// photon within u_radius (the kNN search), i.e. the local photon density; a query
// that finds none stays unseeded and tries again next pass.
// Budgets: a search that spends KNN_MAX_EXAMINED / KNN_MAX_CELLS or llvmpipe's loop
// cap (lib/knn.glsl) still returns its partial estimate, and is counted.
#define WAVEFRONT_ESTIMATES
#define WAVEFRONT_RADIANCE
#define WAVEFRONT_STATS
#include "lib/dispatch.glsl"
#include "lib/frame.glsl"
#include "lib/rng.glsl"
#include "lib/wavefront.glsl"
// Before the variant blocks below: the loader includes a file once, where it first appears.
#include "lib/gather_walls.glsl"

#ifndef HAS_MICROFACET
#define HAS_MICROFACET 1
#endif
#if HAS_MICROFACET
// Glossy queries (ESTIMATE_BSDF): each photon counts pi f(wo, wi_p), the BRDF for its
// own incoming direction (pbrt-v4's SPPM), against the 1/pi the estimate applies to
// a Lambertian query's albedo. Set per query by estimateBrdfBegin.
#include "lib/gltf_brdf.glsl"
bool estimateGlossy = false;
Brdf estimateBrdf;
ShadingFrame estimateFrame;
vec3 estimateWo;
vec3 photonFluxWeight(vec3 photonDirection) {
    if (!estimateGlossy) return vec3(1.0);
    return PI * brdfEval(estimateBrdf, estimateWo, toLocal(estimateFrame, -photonDirection));
}
#define PHOTON_FLUX_WEIGHT
#endif
#include "lib/radiance_estimate.glsl"
#include "lib/camera_connection.glsl"

#ifndef HAS_VIEW_OCCUPANCY
#define HAS_VIEW_OCCUPANCY 0
#endif
#if HAS_VIEW_OCCUPANCY
// Where the eye reads the maps, for the emission guides (worker/photons/emission_guide.h).
#include "lib/view_occupancy.glsl"
layout(std430, binding = BINDING_VIEW_OCCUPANCY) restrict buffer Occupancy { uint occupancy[]; };
#endif

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_SPPM_PIXELS) restrict buffer SppmPixels { GpuSppmPixel sppmPixels[]; };
layout(std430, binding = BINDING_SPPM_RADII) restrict buffer SppmRadii { uint sppmRadii[]; };

uniform uint u_mapBit;
uniform uint u_k;
uniform float u_radius;
uniform uint u_coneFilter;
// SPPM_PIXELS is bound at the wave's band (render/image_bands.h): entries
// [map][layer][pixel - u_firstPixel] of the band's u_pixelCount pixels.
uniform uint u_sppmBase;    // first statistics entry of this map in the band
uniform uint u_pixelCount;  // entries per slot layer: the band's pixels
uniform uint u_firstPixel;  // the band's first pixel
uniform float u_alpha;      // SPPM: fraction of new photons kept, N' = N + alpha M
uniform uint u_radiusBase;  // SPPM: this map's first bin in SPPM_RADII
uniform float u_radiusCap;  // SPPM: the largest radius a pixel gathers with (photon_maps.h); 0: none
uniform uint u_markView;    // 1: this pass marks the view occupancy (HAS_VIEW_OCCUPANCY)
// Camera connections (photons/camera_connect.comp) of the caustic map's light paths:
// 0 none; 1 a first-hit (ESTIMATE_PRIMARY) caustic merge takes its balance-heuristic
// weight against them, and none while the pixel seeds its radius; 2 they carry that
// caustic alone and the merge is skipped (cameraConnections = only).
uniform uint u_cameraConnections;

// SPPM's seeding back-off (estimateSppm).
#define SPPM_SEED_FREE_TRIES 2u
#define SPPM_SEED_MOST_BACKOFF 4u
const uint SPPM_SEED_STREAM = 0x20000u;

#define ESTIMATOR_KNN 0u
#define ESTIMATOR_RADIUS 1u
#define ESTIMATOR_SPPM 2u
// One program per estimator (EyePasses compiles the ones a render uses): a program
// holds only its own search, so the fixed-radius gather carries no kNN heap (64-entry
// private arrays, which a GPU keeps in local memory for every path of the program).
#ifndef ESTIMATOR
#error "estimate.comp needs ESTIMATOR (ESTIMATOR_KNN, ESTIMATOR_RADIUS or ESTIMATOR_SPPM)"
#endif

// One SPPM query: gathers within the pixel's radius, returns this pass's radiance
// (before the weight) and updates the statistics in place.
vec3 estimateSppm(GpuEstimateQuery q, out bool truncated) {
    uint entry = u_sppmBase + q.meta.w * u_pixelCount + (q.meta.z - u_firstPixel);
    GpuSppmPixel p = sppmPixels[entry];
    float R = p.tau.w;
    truncated = false;
    float seedWeight = 1.0;
    // Shared with the camera connections: the merge's weight, from the radius the
    // connection pass read (this one before the update; 0 while seeding: the connection
    // took the whole path).
    bool shareable = u_cameraConnections == 1u && u_mapBit == ESTIMATE_CAUSTIC && (q.meta.y & ESTIMATE_PRIMARY) != 0u;
    float shareWeight = shareable && !(R > 0.0) ? 0.0 : 1.0;
    float radiusCap = u_radiusCap > 0.0 ? u_radiusCap : 3.0e38;
    if (!(R > 0.0)) {
        // Seeding back-off: most pixels of a point-lit scene never see a caustic, and
        // each would pay a seeding search of the caustic map every pass. After
        // SPPM_SEED_FREE_TRIES searches that found nothing (count.w), a pixel searches
        // with probability 2^-(f - SPPM_SEED_FREE_TRIES + 1) (at least 2^-SPPM_SEED_MOST_BACKOFF)
        // and a pass that does weighs its estimate by the inverse: Russian roulette, so
        // the expected image is the same and a dark pixel costs a sixteenth.
        uint failures = uint(p.count.w);
        if (failures >= SPPM_SEED_FREE_TRIES) {
            uint backoff = min(failures - SPPM_SEED_FREE_TRIES + 1u, SPPM_SEED_MOST_BACKOFF);
            float keep = 1.0 / float(1u << backoff);
            Rng rng = rngCreate(jobSeed(), passIndex(), q.meta.z, SPPM_SEED_STREAM + u_sppmBase + q.meta.w);
            if (!(rngNext(rng) < keep)) return vec3(0.0);
            seedWeight = 1.0 / keep;
        }
        float radius2;
        // (A query farther from the grid's box than the limit ends at once: the walk
        // starts from the box's distance, lib/knn.glsl.)
        uint found = knnSearch(q.position.xyz, q.normal.xyz, u_k, min(u_radius, radiusCap), 0u, 0u, radius2,
                               truncated);
        if (found == 0u) {  // nothing near yet: seed next pass
            p.count.w = float(failures + 1u);
            sppmPixels[entry] = p;
            return vec3(0.0);
        }
        R = sqrt(radius2);
    }
    // The cap follows PPPM's schedule, so a capped pixel's radius still shrinks to 0.
    R = min(R, radiusCap);
    if (shareable && shareWeight > 0.0) {
        float density = cameraView(q.position.xyz, q.normal.xyz).density;
        R = min(R, sharedMergeRadius(density));
        shareWeight = mergeWeight(R, density);
    }
    PhotonGather g = gatherPhotons(q.position.xyz, q.normal.xyz, R, 0u, 0u);
    truncated = truncated || g.truncated;
    // Walls cut the disc (lib/gather_walls.glsl): the photons found are those of its
    // part f before them, so this pass's flux and count stand for f of the disc's.
    float f = gatherWallsDiscFraction(q.normal.xyz, R);
    vec3 L = radianceOfGather(vec3(1.0), g, R, false) / f;
    // Hachisuka & Jensen 2009, eqs. (8)-(10); Phi is the pixel's reflected flux
    // weight * (1/pi) * sum Phi_p, in the units of tau.
    float N = p.count.x, M = float(g.count) / f;
    if (g.count > 0u) {
        float newN = N + u_alpha * M;
        float newR = R * sqrt(newN / (N + M));
        vec3 phi = q.weight.rgb * RADIANCE_INV_PI * g.flux / f;
        p.tau = vec4((p.tau.rgb + phi) * (newR * newR) / (R * R), newR);
        p.count = vec4(newN, p.count.y + M, p.count.z + 1.0, 0.0);
    } else {
        p.tau.w = R;  // seeded radius; no photons inside, nothing to update
    }
    sppmPixels[entry] = p;
    // The radius the next pass gathers with, for the next grid's cell size.
    int bin = int(floor(-4.0 * log2(p.tau.w / u_radius)));
    atomicAdd(sppmRadii[u_radiusBase + uint(clamp(bin, 0, SPPM_RADIUS_BINS - 1))], 1u);
    return L * (seedWeight * shareWeight);
}

void main() {
    uint i = globalIndex();
    if (i >= queue.estimateCount) return;
    GpuEstimateQuery q = estimateQueries[i];
    if ((q.meta.y & u_mapBit) == 0u) return;
#if HAS_VIEW_OCCUPANCY
    if (u_markView != 0u) {  // most queries find their side marked: read before the atomic
        uint voxel = occupancyVoxel(q.position.xyz), side = normalSideBits(q.normal.xyz);
        if ((occupancy[voxel] & side) != side) atomicOr(occupancy[voxel], side);
    }
#endif
#if HAS_MICROFACET
    estimateGlossy = (q.meta.y & ESTIMATE_BSDF) != 0u;
    if (estimateGlossy) {
        estimateBrdf.baseColor = q.brdfBase.rgb;
        estimateBrdf.metallic = q.brdfBase.w;
        estimateBrdf.alpha = q.outgoing.w * q.outgoing.w;
        estimateBrdf.f0 = q.brdfLayer.rgb;
        estimateBrdf.specular = q.brdfLayer.w;
        estimateFrame = shadingFrame(q.normal.xyz);
        estimateWo = toLocal(estimateFrame, q.outgoing.xyz);
    }
#endif
    // The connections carry this caustic alone: nothing to merge.
    if (u_cameraConnections == 2u && u_mapBit == ESTIMATE_CAUSTIC && (q.meta.y & ESTIMATE_PRIMARY) != 0u) return;
    // A crowded cell's stride offsets (lib/knn.glsl): per pixel, slot layer, map and pass,
    // never the query's place in the queue, whose order the atomics of shade decide.
    photonGatherSeed = knnHash(jobSeed() ^ knnHash(passIndex() ^ knnHash(q.meta.z ^ (q.meta.w << 24) ^ (u_mapBit << 30))));
    bool cone = u_coneFilter != 0u;
    bool truncated = false;
    loadGatherWalls(q.wallNormals, q.wallDistances);
    vec3 L;
    if (ESTIMATOR == ESTIMATOR_SPPM) {
        L = estimateSppm(q, truncated);
    } else if (ESTIMATOR == ESTIMATOR_KNN) {
        float radius2;
        uint count = knnSearch(q.position.xyz, q.normal.xyz, u_k, min(u_radius, q.position.w), 0u, 0u, radius2,
                               truncated);
        // (The cone filter's norm is the whole disc's: near a wall it is approximate.)
        L = knnRadianceOfFound(vec3(1.0), count, u_k, radius2, cone) /
            gatherWallsDiscFraction(q.normal.xyz, sqrt(radius2));
    } else {
        float radius = min(u_radius, q.position.w);
        PhotonGather g = gatherPhotons(q.position.xyz, q.normal.xyz, radius, 0u, 0u);
        truncated = g.truncated;
        L = radianceOfGather(vec3(1.0), g, radius, cone) / gatherWallsDiscFraction(q.normal.xyz, radius);
    }
    if (truncated) atomicAdd(stats.truncatedSearches, 1u);
    if (u_mapBit == ESTIMATE_CAUSTIC && any(greaterThan(L, vec3(0.0)))) atomicAdd(stats.causticEstimatesLit, 1u);
    passRadiance[q.meta.x].rgb += q.weight.rgb * L;
}
