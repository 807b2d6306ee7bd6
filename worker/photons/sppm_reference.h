// CPU reference of the SPPM estimate of shaders/render/estimate.comp (estimator 2):
// stochastic progressive photon mapping's per-pixel statistics (Hachisuka & Jensen
// 2009, §4) with the first radius from the k-th nearest photon. Brute force over all
// photons (knn_reference.h), in double for the sums, so the GPU pass can be checked
// against it pixel by pixel.
//
// One pass at one pixel, with M accepted photons of total power S within R:
//   L   = weight * S / (pi^2 R^2)             (added to the image; see below)
//   Phi = weight * S / pi                     (the pixel's reflected flux)
//   N'  = N + alpha M,  R' = R sqrt(N' / (N + M)),  tau' = (tau + Phi) R'^2 / R^2
// Since tau_n / R_n^2 = sum_i Phi_i / R_(i-1)^2, the paper's pixel value
// tau_n / (n pi R_n^2) is the mean of the passes' L: sppmRadiance() below.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "photons/knn_reference.h"

namespace pf {

struct SppmPixelReference {
    glm::dvec3 tau{0.0};
    double radius = 0;  // 0: not seeded
    double n = 0;       // alpha-weighted count N
    double found = 0;   // photons found in all passes
    double passes = 0;  // passes that found photons
};

// The statistics update alone, for M photons and reflected flux phi.
void sppmUpdate(SppmPixelReference& p, double m, const glm::dvec3& phi, double alpha);

// One pass of the estimate at x (normal n filters photons as the GPU does; weight =
// throughput * albedo). Seeds the radius from the k-th nearest photon within
// maxRadius when unseeded; returns the radiance this pass adds.
glm::dvec3 sppmEstimateReference(SppmPixelReference& p, const std::vector<gpu::GpuPhoton>& photons,
                                 const glm::vec3& x, const glm::vec3& n, const glm::dvec3& weight,
                                 uint32_t k, float maxRadius, double alpha);

// The paper's pixel value tau / (passes pi R^2) after `passes` photon passes.
glm::dvec3 sppmRadiance(const SppmPixelReference& p, double passes);

}  // namespace pf
