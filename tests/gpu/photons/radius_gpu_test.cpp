// The GPU fixed-radius gather and estimate (shaders/lib/radiance_estimate.glsl)
// against the brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "knn_harness.h"
#include "shared/bindings.h"
#include "photons/knn_reference.h"

namespace pf::test {

TEST(KnnRadiusGpu, UniformPhotonsMatchBruteForce) {
    const auto photons = uniformPhotons(20000, glm::vec3(0), glm::vec3(1), 41);
    KnnPhotonMap map(photons, gridOver(photons, 0.075f));
    const auto queries =
        uniformQueries(256, glm::vec3(-0.05f), glm::vec3(1.05f), 0.08f, 42);
    for (bool cone : {false, true}) {
        KnnOptions o;
        o.coneFilter = cone;
        const auto r = expectRadiusMatches(map, queries, o);
        EXPECT_GT(r[0].count, 10u);
    }
}

TEST(KnnRadiusGpu, ClusteredPhotonsAndRadiiOfManyCells) {
    const auto photons = clusteredPhotons(3, 4000, 0.03f, 3000, 43);
    KnnPhotonMap map(photons, gridOver(photons, 0.04f));
    auto queries = uniformQueries(128, glm::vec3(0), glm::vec3(1), 0.03f, 44);
    const auto wide = uniformQueries(32, glm::vec3(0), glm::vec3(1), 0.15f, 45);
    queries.insert(queries.end(), wide.begin(), wide.end());
    KnnOptions o;
    o.coneFilter = true;
    expectRadiusMatches(map, queries, o);
}

TEST(KnnRadiusGpu, PlaneWithSurfaceAndCausticFilters) {
    const auto photons = planePhotons(20000, 0.2f, 46);
    Bounds b;
    for (const auto& p : photons) b.extend(glm::vec3(p.position));
    KnnPhotonMap map(photons, choosePhotonGrid(b, 1.0, uint32_t(photons.size())));
    const auto queries = uniformQueries(256, glm::vec3(0, 0, 0.5f), glm::vec3(1, 1, 0.5f),
                                        0.05f, 47, glm::vec3(0, 0, 1));
    KnnOptions o;
    expectRadiusMatches(map, queries, o);
    o.flagMask = PHOTON_FLAG_CAUSTIC;
    o.flagValue = PHOTON_FLAG_CAUSTIC;
    expectRadiusMatches(map, queries, o);
}

TEST(KnnRadiusGpu, EmptyMapsAndQueriesOutsideFindNothing) {
    KnnPhotonMap empty({}, gridOver({}, 0.1f));
    auto queries = uniformQueries(32, glm::vec3(-2), glm::vec3(2), 0.5f, 48);
    for (const auto& r : expectRadiusMatches(empty, queries, {})) EXPECT_EQ(r.count, 0u);
    const auto photons = uniformPhotons(5000, glm::vec3(0), glm::vec3(1), 49);
    KnnPhotonMap map(photons, gridOver(photons, 0.1f));
    queries = {{glm::vec4(3, 3, 3, 0.5f), glm::vec4(0)},
               {glm::vec4(1.1f, 0.5f, 0.5f, 0.3f), glm::vec4(0)},
               {glm::vec4(std::nanf(""), 0, 0, 0.3f), glm::vec4(0)},
               {glm::vec4(0.5f, 0.5f, 0.5f, 0.0f), glm::vec4(0)}};
    const auto r = expectRadiusMatches(map, queries, {});
    EXPECT_EQ(r[0].count, 0u);
    EXPECT_GT(r[1].count, 0u);
    EXPECT_EQ(r[2].count, 0u);
    EXPECT_EQ(r[3].count, 0u);
}

// One cell holding 100 000 photons, each query's disc thousands: the gather reads the
// cell at a stride (lib/knn.glsl, KNN_GATHER_CELL_SHARE) and weighs each photon read by
// it, within the budget and never truncated, and the counts and fluxes it reports are
// the brute force's within sampling noise (about 1/sqrt(reads) = 3 %).
TEST(KnnRadiusGpu, CrowdedCellIsReadAtAStrideWithinTheBudget) {
    const auto photons = uniformPhotons(100000, glm::vec3(0.3f), glm::vec3(0.45f), 50);
    gpu::GpuPhotonGrid g{};
    g.origin = glm::vec4(0, 0, 0, 0.25f);
    g.dims = glm::uvec4(4, 4, 4, 64);
    KnnPhotonMap map(photons, g);
    const auto queries = uniformQueries(16, glm::vec3(0.3f), glm::vec3(0.45f), 0.1f, 51);
    const auto r = runRadiusQueries(map, queries, {});
    double countRatio = 0, fluxRatio = 0;
    for (size_t q = 0; q < r.size(); ++q) {
        EXPECT_FALSE(r[q].truncated) << "query " << q;
        const auto found = radiusBruteForce(map.photons(), glm::vec3(queries[q].position), queries[q].position.w, {});
        ASSERT_GT(found.size(), 16384u) << "the disc alone holds more than the budget";
        double flux = 0;
        for (uint32_t i : found) flux += map.photons()[i].power.x;
        EXPECT_NEAR(r[q].count / double(found.size()), 1.0, 0.15) << "query " << q;
        EXPECT_NEAR(r[q].flux.x / flux, 1.0, 0.15) << "query " << q;
        countRatio += r[q].count / double(found.size()) / r.size();
        fluxRatio += r[q].flux.x / flux / r.size();
    }
    EXPECT_NEAR(countRatio, 1.0, 0.04);
    EXPECT_NEAR(fluxRatio, 1.0, 0.04);
}

// Below the share nothing is subsampled: a cell of 2 000 photons is read whole and the
// gather equals the brute force exactly (the tests above hold such cells too).
TEST(KnnRadiusGpu, CellsWithinTheShareAreReadWhole) {
    const auto photons = uniformPhotons(2000, glm::vec3(0.3f), glm::vec3(0.45f), 52);
    gpu::GpuPhotonGrid g{};
    g.origin = glm::vec4(0, 0, 0, 0.25f);
    g.dims = glm::uvec4(4, 4, 4, 64);
    KnnPhotonMap map(photons, g);
    expectRadiusMatches(map, uniformQueries(16, glm::vec3(0.3f), glm::vec3(0.45f), 0.1f, 53), {});
}

}  // namespace pf::test

namespace pf::test {

// A table top (z = 0.08, up) over a floor (z = 0, up): the floor's photons lie within
// the top's query spheres and arrive from above, so the direction test alone takes
// them; lying more than KNN_SURFACE_SLAB x the radius behind the top's plane, they stay
// out (on the GPU as in the brute force), and the top gathers its own light only.
TEST(KnnRadiusGpu, ATableTopDoesNotGatherTheFloorBeneathIt) {
    std::mt19937 rng(61);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<gpu::GpuPhoton> photons;
    auto add = [&](glm::vec3 p) {
        gpu::GpuPhoton ph{};
        ph.position = glm::vec4(p, 0.0f);
        ph.power = glm::vec4(1.0f);
        ph.direction = glm::vec4(glm::normalize(glm::vec3(0.3f, 0.2f, -1.0f)), 0.0f);
        photons.push_back(ph);
    };
    constexpr float kTop = 0.08f;
    for (int i = 0; i < 4000; ++i) add({u(rng), u(rng), 0.0f});
    for (int i = 0; i < 4000; ++i) add({u(rng), u(rng), kTop});
    KnnPhotonMap map(photons, gridOver(photons, 0.05f));
    std::vector<KnnQuery> queries;
    for (int i = 0; i < 16; ++i)
        queries.push_back({glm::vec4(0.2f + 0.04f * i, 0.3f + 0.03f * i, kTop, 0.1f), glm::vec4(0, 0, 1, 0)});
    const auto r = expectRadiusMatches(map, queries, {});
    for (size_t q = 0; q < queries.size(); ++q) {
        size_t top = 0;
        for (const auto& p : photons)
            top += p.position.z == kTop && photonDistance2(glm::vec3(p.position), glm::vec3(queries[q].position)) <=
                                               queries[q].position.w * queries[q].position.w;
        EXPECT_EQ(r[q].count, top) << "query " << q << ": the floor's photons stay out";
    }
}

}  // namespace pf::test
