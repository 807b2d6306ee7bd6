// The CPU reference of SPPM's per-pixel statistics (worker/photons/sppm_reference.h):
// the update of Hachisuka & Jensen 2009, the seed from the k-th nearest photon, and the
// identity that lets the GPU put SPPM into the ordinary even/odd image sums.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "photons/sppm_reference.h"

namespace pf {
namespace {

std::vector<gpu::GpuPhoton> planePhotons(size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<gpu::GpuPhoton> out(n);
    for (auto& p : out) {
        p.position = glm::vec4(u(rng), u(rng), 0.0f, 0.0f);
        p.power = glm::vec4(glm::vec3(1.0f / float(n)) * (0.5f + u(rng)), 0.0f);
        p.direction = glm::vec4(0.0f, 0.0f, -1.0f, 0.0f);
    }
    return out;
}

}  // namespace

TEST(SppmReference, UpdateFollowsThePaper) {
    SppmPixelReference p;
    p.radius = 2.0;
    sppmUpdate(p, 10.0, glm::dvec3(1.0), 0.5);
    EXPECT_DOUBLE_EQ(p.n, 5.0);                        // N' = N + alpha M
    EXPECT_DOUBLE_EQ(p.radius, 2.0 * std::sqrt(0.5));  // R' = R sqrt(N'/(N+M))
    EXPECT_DOUBLE_EQ(p.tau.x, 0.5);                    // tau' = (tau+Phi) R'^2/R^2
    sppmUpdate(p, 0.0, glm::dvec3(7.0), 0.5);          // no photons: nothing changes
    EXPECT_DOUBLE_EQ(p.n, 5.0);
    EXPECT_DOUBLE_EQ(p.tau.x, 0.5);
}

TEST(SppmReference, SeedsTheRadiusFromTheKthNearestPhoton) {
    const auto photons = planePhotons(4000, 3);
    SppmPixelReference p;
    const glm::vec3 x(0.5f, 0.5f, 0.0f), n(0.0f, 0.0f, 1.0f);
    sppmEstimateReference(p, photons, x, n, glm::dvec3(1.0), 16, 1.0f, 0.7);
    const KnnResult knn = knnBruteForce(photons, x, 16, 1.0f, PhotonFilter{n, 0, 0});
    EXPECT_NEAR(p.radius, std::sqrt(knn.radius2) * std::sqrt(0.7), 1e-6);
    EXPECT_DOUBLE_EQ(p.found, 16.0);
}

// tau_n / (n pi R_n^2) equals the mean of the passes' estimates, each with the
// radius the pixel had in that pass: SPPM fits the progressive image sums.
TEST(SppmReference, PixelValueIsTheMeanOfThePassEstimates) {
    SppmPixelReference p;
    glm::dvec3 sum(0.0);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> jitter(-0.01f, 0.01f);
    const int passes = 24;
    for (int pass = 0; pass < passes; ++pass) {
        const auto photons = planePhotons(3000, 100 + pass);
        const glm::vec3 x(0.4f + jitter(rng), 0.6f + jitter(rng), 0.0f);
        sum += sppmEstimateReference(p, photons, x, glm::vec3(0, 0, 1), glm::dvec3(0.8), 32, 1.0f, 0.7);
    }
    const glm::dvec3 value = sppmRadiance(p, passes);
    // Exact but for the radius kept in float between passes, as on the GPU.
    EXPECT_NEAR(value.x, sum.x / passes, 1e-6 * value.x);
    // Uniform flux density E = 1 W per unit area: L = albedo E / pi within the noise.
    EXPECT_NEAR(value.x, 0.8 / 3.14159265358979, 0.1 * 0.8 / 3.14159265358979);
    EXPECT_LT(p.radius, 0.8 * std::sqrt(32.0 / (3.14159265358979 * 3000)));  // shrank
}

}  // namespace pf
