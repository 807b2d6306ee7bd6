// Photon-map radiance estimates at a diffuse point (Jensen's density estimate, as
// Purcell et al. 2003, §2.3 compute it from the kNN-grid):
//   L = (albedo / π) · Σ Φ_p w_p / (π r² · norm)
// kNN: over the k nearest accepted photons (lib/knn.glsl) but the k-th, which only
// sets r (see knnRadianceOfFound); r is the distance of the k-th, or maxRadius when fewer than k lie within it (the whole ball of maxRadius was
// searched, so its area is the right denominator).
// Fixed radius: over every accepted photon within r, visiting only cells that
// overlap the sphere, with the same budgets (KNN_MAX_EXAMINED, KNN_MAX_CELLS).
// Cone filter (Jensen 1996): w_p = 1 − d_p / (κ r), norm = 1 − 2 / (3κ), κ = 1;
// without it w_p = 1, norm = 1.
// Filter: flagMask/flagValue pick photons with (flags & flagMask) == flagValue
// (PHOTON_FLAG_CAUSTIC selects the caustic photons of a mixed map; mask 0 takes all);
// a non-zero n takes only photons that arrived from n's side.
// Reads: the photon grid buffers (lib/photon_grid.glsl, through lib/knn.glsl).
// Limits: returns 0 where nothing was found or the radius is 0 or not finite; a
// truncated search (budget spent) still returns its approximate estimate.
#ifndef PF_LIB_RADIANCE_ESTIMATE_GLSL
#define PF_LIB_RADIANCE_ESTIMATE_GLSL

#include "lib/knn.glsl"

#define RADIANCE_CONE_KAPPA 1.0
#define RADIANCE_INV_PI 0.31830988618379067

float coneFilterNorm(bool coneFilter) {
    return coneFilter ? 1.0 - 2.0 / (3.0 * RADIANCE_CONE_KAPPA) : 1.0;
}

// (albedo/π) · weighted flux / (π r² · norm)
vec3 densityToRadiance(vec3 albedo, vec3 flux, float radius2, bool coneFilter) {
    float area = radius2 * coneFilterNorm(coneFilter);
    return albedo * RADIANCE_INV_PI * flux * RADIANCE_INV_PI / area;
}

// The estimate over the photons a knnSearch() for k left in knnIndex/knnDist2.
// When the k-th photon set the radius it lies on the ball's boundary, and counting it
// biases the estimate by k/(k−1): for a uniform density the k−1 inside are the
// unbiased count, E[(k−1)/(π r_k²)] = density. So that photon is left out (the cone
// filter already weighs it 0). With fewer than k found the radius is maxRadius and
// every photon inside counts.
vec3 knnRadianceOfFound(vec3 albedo, uint count, uint k, float radius2, bool coneFilter) {
    if (count == 0u || !(radius2 > 0.0) || isinf(radius2)) return vec3(0.0);
    float r = sqrt(radius2);
    bool onBoundary = count >= 2u && count == min(k, uint(KNN_MAX_K));
    vec3 sum = vec3(0.0);
    for (uint i = 0u; i < count; ++i) {
        if (onBoundary && knnDist2[i] == radius2) {
            onBoundary = false;  // only one photon is the k-th
            continue;
        }
        float w = 1.0;
        if (coneFilter) w = max(1.0 - sqrt(knnDist2[i]) / (RADIANCE_CONE_KAPPA * r), 0.0);
        vec3 weight = vec3(w);
#ifdef PHOTON_FLUX_WEIGHT
        weight *= photonFluxWeight(gridPhotonDirection(knnIndex[i]).xyz);
#endif
        sum += gridPhotonPower(knnIndex[i]) * weight;
    }
    return densityToRadiance(albedo, sum, radius2, coneFilter);
}

vec3 estimateRadianceKnn(vec3 x, vec3 n, vec3 albedo, uint k, float maxRadius,
                         bool coneFilter, uint flagMask, uint flagValue) {
    float radius2;
    bool truncated;
    uint count = knnSearch(x, n, k, maxRadius, flagMask, flagValue, radius2, truncated);
    return knnRadianceOfFound(albedo, count, k, radius2, coneFilter);
}

// Every accepted photon within `radius` of x.
struct PhotonGather {
    uint count;
    vec3 flux;      // Σ Φ_p
    vec3 coneFlux;  // Σ Φ_p (1 − d_p / (κ r))
    bool truncated;
};

PhotonGather gatherPhotons(vec3 x, vec3 n, float radius, uint flagMask, uint flagValue) {
    PhotonGather g;
    g.count = photonShellWalk(x, n, 0u, radius, flagMask, flagValue, true,
                              RADIANCE_CONE_KAPPA * radius, g.truncated);
    g.flux = photonGatherFlux;
    g.coneFlux = photonGatherConeFlux;
    return g;
}

vec3 radianceOfGather(vec3 albedo, PhotonGather g, float radius, bool coneFilter) {
    float radius2 = radius * radius;
    if (g.count == 0u || !(radius2 > 0.0) || isinf(radius2)) return vec3(0.0);
    vec3 flux = coneFilter ? g.coneFlux : g.flux;
    return densityToRadiance(albedo, flux, radius2, coneFilter);
}

vec3 estimateRadianceRadius(vec3 x, vec3 n, vec3 albedo, float radius, bool coneFilter,
                            uint flagMask, uint flagValue) {
    PhotonGather g = gatherPhotons(x, n, radius, flagMask, flagValue);
    return radianceOfGather(albedo, g, radius, coneFilter);
}

#endif
