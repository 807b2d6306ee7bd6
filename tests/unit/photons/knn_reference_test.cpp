// The CPU brute force of worker/photons/knn_reference.h: what the GPU kNN-grid is
// measured against must itself be right.
#include "photons/knn_reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shared/bindings.h"

namespace pf {
namespace {

constexpr double kPi = 3.14159265358979323846;

gpu::GpuPhoton photonAt(glm::vec3 p, float power = 1.0f, glm::vec3 dir = {0, 0, -1},
                        uint32_t flags = 0) {
    gpu::GpuPhoton g{};
    g.position = glm::vec4(p, 0);
    g.power = glm::vec4(glm::vec3(power), 0);
    g.direction = glm::vec4(dir, gpu::bitsToFloat(flags));
    return g;
}

// Photons on the x axis at 0, 1, 2, ... (power i + 1).
std::vector<gpu::GpuPhoton> lineOfPhotons(int n) {
    std::vector<gpu::GpuPhoton> out;
    for (int i = 0; i < n; ++i) out.push_back(photonAt({float(i), 0, 0}, float(i + 1)));
    return out;
}

}  // namespace

TEST(KnnReference, DistanceIsTheRoundedFloatSum) {
    EXPECT_EQ(photonDistance2({1, 2, 3}, {0, 0, 0}), 14.0f);
    EXPECT_EQ(photonDistance2({0.5f, 0, 0}, {0, 0.25f, 0}), 0.3125f);
    // (dx² + dy²) + dz², each rounded to float: never an fma.
    const glm::vec3 p(0.1f, 0.2f, 0.3f), x(0.7f, -0.4f, 0.05f);
    const glm::vec3 d = p - x;
    volatile float xx = d.x * d.x, yy = d.y * d.y, zz = d.z * d.z;
    volatile float sum = xx + yy;
    volatile float expected = sum + zz;
    EXPECT_EQ(photonDistance2(p, x), expected);
}

TEST(KnnReference, FindsTheKNearestSortedWithTiesByIndex) {
    const auto photons = lineOfPhotons(10);
    const auto r = knnBruteForce(photons, {4.5f, 0, 0}, 4, 100.0f);
    ASSERT_EQ(r.indices.size(), 4u);
    EXPECT_EQ(r.indices, (std::vector<uint32_t>{4, 5, 3, 6}));  // 4 and 5 tie at 0.25
    EXPECT_EQ(r.dist2, (std::vector<float>{0.25f, 0.25f, 2.25f, 2.25f}));
    EXPECT_EQ(r.radius2, 2.25f);
}

TEST(KnnReference, MaxRadiusIsInclusiveAndSetsTheRadiusWhenFewerAreFound) {
    const auto photons = lineOfPhotons(10);
    const auto r = knnBruteForce(photons, {0, 0, 0}, 8, 2.0f);
    EXPECT_EQ(r.indices, (std::vector<uint32_t>{0, 1, 2}));  // d = 2 counts
    EXPECT_EQ(r.radius2, 4.0f);
}

TEST(KnnReference, DegenerateQueriesFindNothing) {
    const auto photons = lineOfPhotons(10);
    EXPECT_TRUE(knnBruteForce(photons, {0, 0, 0}, 0, 5.0f).indices.empty());
    EXPECT_TRUE(knnBruteForce(photons, {0, 0, 0}, 4, 0.0f).indices.empty());
    EXPECT_TRUE(knnBruteForce(photons, {0, 0, 0}, 4, -1.0f).indices.empty());
    EXPECT_TRUE(knnBruteForce(photons, {std::nanf(""), 0, 0}, 4, 5.0f).indices.empty());
    EXPECT_TRUE(knnBruteForce({}, {0, 0, 0}, 4, 5.0f).indices.empty());
    EXPECT_EQ(knnBruteForce(photons, {0, 0, 0}, 4, 3.0f).radius2, 9.0f);
}

TEST(KnnReference, KIsClampedToTheLargestK) {
    const auto photons = lineOfPhotons(200);
    EXPECT_EQ(knnBruteForce(photons, {0, 0, 0}, 1000, 1e6f).indices.size(),
              size_t(KNN_MAX_K));
    EXPECT_EQ(knnBruteForce(lineOfPhotons(5), {0, 0, 0}, 64, 1e6f).indices.size(), 5u);
}

TEST(KnnReference, FiltersByFlagAndBySide) {
    std::vector<gpu::GpuPhoton> photons = {
        photonAt({0, 0, 0}, 1, {0, 0, -1}, PHOTON_FLAG_CAUSTIC),
        photonAt({0.1f, 0, 0}, 1, {0, 0, 1}, PHOTON_FLAG_CAUSTIC),  // from below
        photonAt({0.2f, 0, 0}, 1, {0, 0, -1}, 0),
    };
    const glm::vec3 x(0);
    PhotonFilter caustic{glm::vec3(0), PHOTON_FLAG_CAUSTIC, PHOTON_FLAG_CAUSTIC};
    EXPECT_EQ(knnBruteForce(photons, x, 8, 1, caustic).indices,
              (std::vector<uint32_t>{0, 1}));
    PhotonFilter global{glm::vec3(0), PHOTON_FLAG_CAUSTIC, 0};
    EXPECT_EQ(knnBruteForce(photons, x, 8, 1, global).indices,
              (std::vector<uint32_t>{2}));
    PhotonFilter above{glm::vec3(0, 0, 1), 0, 0};
    EXPECT_EQ(knnBruteForce(photons, x, 8, 1, above).indices,
              (std::vector<uint32_t>{0, 2}));
    EXPECT_EQ(radiusBruteForce(photons, x, 1, above), (std::vector<uint32_t>{0, 2}));
}

TEST(KnnReference, RadiusGatherIsInclusive) {
    const auto photons = lineOfPhotons(10);
    EXPECT_EQ(radiusBruteForce(photons, {3, 0, 0}, 1.0f),
              (std::vector<uint32_t>{2, 3, 4}));
    EXPECT_TRUE(radiusBruteForce(photons, {3, 0, 0}, 0.0f).empty());
}

TEST(KnnReference, EstimateOfOnePhoton) {
    const std::vector<gpu::GpuPhoton> photons = {photonAt({0, 0, 0}, 2.0f)};
    // L = (a/π) Φ / (π r²), and with the cone filter w = 1 at d = 0, norm = 1/3.
    const auto plain =
        radianceEstimate(photons, {0}, {0, 0, 0}, glm::dvec3(0.5), 1.0, false);
    EXPECT_NEAR(plain.x, 0.5 / kPi * 2.0 / kPi, 1e-12);
    const auto cone =
        radianceEstimate(photons, {0}, {0, 0, 0}, glm::dvec3(0.5), 4.0, true);
    EXPECT_NEAR(cone.x, 0.5 / kPi * 2.0 / (kPi * 4.0 / 3.0), 1e-12);
    EXPECT_EQ(radianceEstimate(photons, {}, {0, 0, 0}, glm::dvec3(1), 1.0, false),
              glm::dvec3(0));
    EXPECT_EQ(radianceEstimate(photons, {0}, {0, 0, 0}, glm::dvec3(1), 0.0, false),
              glm::dvec3(0));
}

TEST(KnnReference, EstimatesRecoverAUniformIrradiance) {
    // N photons of flux Φ on the unit square: irradiance E = N Φ, so a diffuse
    // surface of albedo a has L = a E / π; both filters are normalised to give it.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0, 1);
    const int n = 200000;
    const float flux = 1e-5f;
    std::vector<gpu::GpuPhoton> photons;
    for (int i = 0; i < n; ++i) photons.push_back(photonAt({u(rng), u(rng), 0}, flux));
    const double expected = 0.8 * n * flux / kPi;
    const glm::vec3 x(0.5f, 0.5f, 0);
    for (bool cone : {false, true}) {
        EXPECT_NEAR(radianceRadiusReference(photons, x, glm::dvec3(0.8), 0.05f, cone).x,
                    expected, 0.05 * expected);
        EXPECT_NEAR(radianceKnnReference(photons, x, glm::dvec3(0.8), 64, 1.0f, cone).x,
                    expected, 0.25 * expected);
    }
}

}  // namespace pf
