// The GPU kNN-grid (shaders/lib/knn.glsl) against the brute force on photon sets of
// different shapes; the tie rule is in knn_harness.h.
#include <gtest/gtest.h>

#include "knn_harness.h"
#include "shared/bindings.h"

namespace pf::test {

TEST(KnnGpu, UniformPhotonsMatchBruteForceForEveryK) {
    const auto photons = uniformPhotons(20000, glm::vec3(0), glm::vec3(1), 1);
    KnnPhotonMap map(photons, gridOver(photons, 0.075f));  // about 8 photons a cell
    const auto queries =
        uniformQueries(384, glm::vec3(-0.05f), glm::vec3(1.05f), 0.25f, 2);
    for (uint32_t k : {1u, 16u, uint32_t(KNN_MAX_K)}) {
        KnnOptions o;
        o.k = k;
        auto results = expectKnnMatches(map, queries, o);
        EXPECT_EQ(results[0].count, k);
    }
}

TEST(KnnGpu, ConeFilterAndSmallMaxRadiusMatchBruteForce) {
    const auto photons = uniformPhotons(20000, glm::vec3(0), glm::vec3(1), 3);
    KnnPhotonMap map(photons, gridOver(photons, 0.075f));
    // maxRadius 0.04 holds about 5 photons: many queries find fewer than k.
    const auto queries = uniformQueries(256, glm::vec3(0), glm::vec3(1), 0.04f, 4);
    KnnOptions o;
    o.k = 8;
    o.coneFilter = true;
    auto results = expectKnnMatches(map, queries, o);
    size_t partial = 0;
    for (const auto& r : results) partial += r.count < o.k;
    EXPECT_GT(partial, 10u);
}

TEST(KnnGpu, ClusteredPhotonsMatchBruteForce) {
    // Dense Gaussian blobs (hundreds of photons a cell) in a sparse background.
    const auto photons = clusteredPhotons(3, 6000, 0.02f, 2000, 5);
    KnnPhotonMap map(photons, gridOver(photons, 0.05f));
    auto queries = uniformQueries(192, glm::vec3(0), glm::vec3(1), 0.5f, 6);
    for (size_t i = 0; i < 64; ++i) {  // queries inside the blobs
        KnnQuery q;
        q.position =
            glm::vec4(glm::vec3(photons[2000 + i * 281].position) + 0.003f, 0.5f);
        q.normal = glm::vec4(0);
        queries.push_back(q);
    }
    for (uint32_t k : {16u, uint32_t(KNN_MAX_K)}) {
        KnnOptions o;
        o.k = k;
        o.coneFilter = k == 16;
        expectKnnMatches(map, queries, o);
    }
}

TEST(KnnGpu, PhotonsOnAPlaneWithTheSurfaceFilter) {
    // The real case: photons on a surface, the grid chosen from its area; a fifth of
    // them arrived from below (the other side of a thin wall) and must not count.
    const auto photons = planePhotons(20000, 0.2f, 7);
    Bounds b;
    for (const auto& p : photons) b.extend(glm::vec3(p.position));
    KnnPhotonMap map(photons, choosePhotonGrid(b, 1.0, uint32_t(photons.size())));
    EXPECT_EQ(map.grid().dims.z, 1u);
    auto queries = uniformQueries(256, glm::vec3(0, 0, 0.5f), glm::vec3(1, 1, 0.5f), 0.1f,
                                  8, glm::vec3(0, 0, 1));
    KnnOptions o;
    o.k = 32;
    auto filtered = expectKnnMatches(map, queries, o);
    for (auto& q : queries) q.normal = glm::vec4(0);
    o.coneFilter = true;
    expectKnnMatches(map, queries, o);
    // A query just above the plane with the normal facing down sees the other side.
    for (auto& q : queries) q.normal = glm::vec4(0, 0, -1, 0);
    expectKnnMatches(map, queries, o);
    EXPECT_EQ(filtered[0].count, 32u);
}

TEST(KnnGpu, CausticFlagSelectsOneKindOfPhoton) {
    const auto photons = uniformPhotons(10000, glm::vec3(0), glm::vec3(1), 9);
    KnnPhotonMap map(photons, gridOver(photons, 0.1f));
    const auto queries = uniformQueries(192, glm::vec3(0), glm::vec3(1), 0.3f, 10);
    KnnOptions o;
    o.k = 24;
    o.flagMask = PHOTON_FLAG_CAUSTIC;
    for (uint32_t value : {uint32_t(PHOTON_FLAG_CAUSTIC), 0u}) {
        o.flagValue = value;
        auto results = expectKnnMatches(map, queries, o);
        for (uint32_t i : results[0].indices) {
            EXPECT_EQ(
                gpu::floatToBits(map.photons()[i].direction.w) & PHOTON_FLAG_CAUSTIC,
                value);
        }
    }
}

TEST(KnnGpu, EstimateRadianceKnnEqualsTheReference) {
    const auto photons = clusteredPhotons(2, 3000, 0.03f, 4000, 11);
    KnnPhotonMap map(photons, gridOver(photons, 0.06f));
    const auto queries =
        uniformQueries(256, glm::vec3(0), glm::vec3(1), 0.2f, 12, glm::vec3(0, 0, 1));
    for (bool cone : {false, true}) {
        KnnOptions o;
        o.k = 40;
        o.coneFilter = cone;
        o.flagMask = PHOTON_FLAG_CAUSTIC;
        const auto estimates = runKnnEstimates(map, queries, o);
        for (size_t q = 0; q < queries.size(); ++q) {
            const glm::vec3 x(queries[q].position);
            const auto expected = radianceKnnReference(
                map.photons(), x, glm::dvec3(o.albedo), o.k, queries[q].position.w, cone,
                filterOf(queries[q], o));
            ASSERT_TRUE(radianceNear(expected, estimates[q], 1e-4)) << "query " << q;
        }
    }
}

}  // namespace pf::test
