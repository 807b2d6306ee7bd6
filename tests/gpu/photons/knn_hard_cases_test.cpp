// The GPU kNN-grid (shaders/lib/knn.glsl) where searches go wrong: empty regions,
// queries outside the grid, k beyond what is stored, an empty map, every photon in
// one cell, huge empty grids, queries and photons exactly on cell boundaries.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "knn_harness.h"
#include "shared/bindings.h"

namespace pf::test {

namespace {

KnnQuery queryAt(glm::vec3 x, float maxRadius, glm::vec3 normal = glm::vec3(0)) {
    return KnnQuery{glm::vec4(x, maxRadius), glm::vec4(normal, 0)};
}

gpu::GpuPhotonGrid cubeGrid(glm::vec3 origin, float cell, uint32_t n) {
    gpu::GpuPhotonGrid g{};
    g.origin = glm::vec4(origin, cell);
    g.dims = glm::uvec4(n, n, n, n * n * n);
    return g;
}

// A truncated result is approximate but must still be a valid one.
void expectValidResult(const KnnPhotonMap& map, const KnnQuery& q, uint32_t k,
                       const KnnGpuResult& r) {
    EXPECT_LE(r.count, k);
    std::set<uint32_t> seen(r.indices.begin(), r.indices.end());
    EXPECT_EQ(seen.size(), r.indices.size());
    for (uint32_t i : r.indices) {
        ASSERT_LT(i, map.photons().size());
        EXPECT_LE(
            photonDistance2(glm::vec3(map.photons()[i].position), glm::vec3(q.position)),
            q.position.w * q.position.w);
    }
}

}  // namespace

TEST(KnnGpuHardCases, EmptyRegionFindsNothingAndTerminates) {
    auto photons = uniformPhotons(3000, glm::vec3(0), glm::vec3(0.2f), 21);
    const auto far = uniformPhotons(3000, glm::vec3(0.8f), glm::vec3(1), 22);
    photons.insert(photons.end(), far.begin(), far.end());
    KnnPhotonMap map(photons, gridOver(photons, 0.05f));
    const std::vector<KnnQuery> queries = {
        queryAt(glm::vec3(0.5f), 0.1f), queryAt(glm::vec3(0.5f, 0.5f, 0.9f), 0.2f),
        queryAt(glm::vec3(0.5f), 0.6f), queryAt(glm::vec3(0.5f), 1e18f)};
    KnnOptions o;
    o.k = 16;
    const auto r = expectKnnMatches(map, queries, o);
    EXPECT_EQ(r[0].count, 0u);
    EXPECT_EQ(r[0].radius2, 0.1f * 0.1f);
    EXPECT_EQ(r[0].radiance, glm::vec3(0));
    EXPECT_EQ(r[1].count, 0u);
    EXPECT_EQ(r[2].count, 16u);
    EXPECT_EQ(r[3].count, 16u);
}

TEST(KnnGpuHardCases, QueriesOutsideTheGridBounds) {
    const auto photons = uniformPhotons(5000, glm::vec3(0), glm::vec3(1), 23);
    KnnPhotonMap map(photons, gridOver(photons, 0.1f));
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<KnnQuery> queries = {
        queryAt(glm::vec3(5), 1.0f),                 // beyond maxRadius of the grid box
        queryAt(glm::vec3(1.2f, 0.5f, 0.5f), 0.5f),  // just outside: finds photons
        queryAt(glm::vec3(-0.3f), 1.0f),
        queryAt(glm::vec3(1e6f, 0, 0), 1.0f),
        queryAt(glm::vec3(3, -2, 0.5f), 1e18f),  // far outside, unbounded radius
        queryAt(glm::vec3(inf, 0, 0), 1.0f),
        queryAt(glm::vec3(-inf, inf, 0), 1e18f),
        queryAt(glm::vec3(std::nanf(""), 0.5f, 0.5f), 1.0f),
    };
    KnnOptions o;
    o.k = 16;
    const auto r = expectKnnMatches(map, queries, o);
    EXPECT_EQ(r[0].count, 0u);
    EXPECT_EQ(r[1].count, 16u);
    EXPECT_EQ(r[3].count, 0u);
    EXPECT_EQ(r[4].count, 16u);
    EXPECT_EQ(r[7].count, 0u);
}

TEST(KnnGpuHardCases, KBeyondWhatIsStoredOrAllowed) {
    const auto few = uniformPhotons(10, glm::vec3(0), glm::vec3(1), 24);
    KnnPhotonMap fewMap(few, gridOver(few, 0.2f));
    KnnOptions o;
    o.k = KNN_MAX_K;
    auto r = expectKnnMatches(fewMap, {queryAt(glm::vec3(0.5f), 10.0f)}, o);
    EXPECT_EQ(r[0].count, 10u);
    EXPECT_EQ(r[0].radius2, 100.0f);  // fewer than k: the whole ball of maxRadius
    const auto many = uniformPhotons(1000, glm::vec3(0), glm::vec3(1), 25);
    KnnPhotonMap manyMap(many, gridOver(many, 0.2f));
    o.k = KNN_MAX_K + 100;  // clamped to KNN_MAX_K, as the brute force does
    r = expectKnnMatches(manyMap, {queryAt(glm::vec3(0.5f), 10.0f)}, o);
    EXPECT_EQ(r[0].count, uint32_t(KNN_MAX_K));
    o.k = 0;
    r = expectKnnMatches(manyMap, {queryAt(glm::vec3(0.5f), 10.0f)}, o);
    EXPECT_EQ(r[0].count, 0u);
}

TEST(KnnGpuHardCases, ZeroPhotonsStored) {
    KnnPhotonMap map({}, gridOver({}, 0.1f));
    KnnOptions o;
    o.k = 8;
    for (const auto& r : expectKnnMatches(
             map, uniformQueries(64, glm::vec3(-2), glm::vec3(2), 0.5f, 26), o)) {
        EXPECT_EQ(r.count, 0u);
    }
    // An unbounded radius walks all 8000 cells: it terminates, exactly on a real GPU,
    // maybe truncated by llvmpipe's loop limit (lib/knn.glsl, LLVMPIPE_LOOP_LIMIT).
    for (const auto& r : runKnnQueries(
             map, uniformQueries(64, glm::vec3(-2), glm::vec3(2), 1e18f, 27), o)) {
        EXPECT_EQ(r.count, 0u);
    }
}

TEST(KnnGpuHardCases, AllPhotonsInOneCellTerminateAndReportTruncation) {
    // 10^6 photons in cell (1,1,1) of a 4³ grid: a search there would read them all,
    // so it stops at KNN_MAX_EXAMINED and says so.
    const auto photons = uniformPhotons(1000000, glm::vec3(0.3f), glm::vec3(0.45f), 27);
    KnnPhotonMap map(photons, cubeGrid(glm::vec3(0), 0.25f, 4));
    auto queries = uniformQueries(64, glm::vec3(0.3f), glm::vec3(0.45f), 0.5f, 28);
    queries.push_back(
        queryAt(glm::vec3(0.95f), 0.3f));  // nothing within: the cell is culled
    KnnOptions o;
    o.k = 16;
    const auto start = std::chrono::steady_clock::now();
    const auto r = runKnnQueries(map, queries, o);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (size_t q = 0; q + 1 < queries.size(); ++q) {
        EXPECT_TRUE(r[q].truncated) << "query " << q;
        EXPECT_EQ(r[q].count, 16u);
        expectValidResult(map, queries[q], o.k, r[q]);
    }
    EXPECT_FALSE(r.back().truncated);
    EXPECT_EQ(r.back().count, 0u);
    EXPECT_LT(seconds, 20.0);
}

TEST(KnnGpuHardCases, AllPhotonsInOneCellAreExactWithABudgetThatCoversThem) {
    // One query a dispatch: llvmpipe's loop limit (lib/knn.glsl, LLVMPIPE_LOOP_LIMIT)
    // counts the loops of 8 invocations together.
    const auto photons = uniformPhotons(30000, glm::vec3(0.3f), glm::vec3(0.45f), 29);
    KnnPhotonMap map(photons, cubeGrid(glm::vec3(0), 0.25f, 4));
    KnnOptions o;
    o.k = KNN_MAX_K;
    o.defines = {{"KNN_MAX_EXAMINED", "40000"}};
    for (const auto& q : uniformQueries(3, glm::vec3(0.2f), glm::vec3(0.5f), 0.5f, 30)) {
        expectKnnMatches(map, {q}, o);
    }
}

TEST(KnnGpuHardCases, SearchesBeyondTheDevicesLoopLimitAreExactOrTruncated) {
    // 10^5 photons read by one query: beyond llvmpipe's 65535 loop iterations, fine on
    // a real GPU. Either way the answer is exact or says it is not.
    const auto photons = uniformPhotons(100000, glm::vec3(0.3f), glm::vec3(0.45f), 33);
    KnnPhotonMap map(photons, cubeGrid(glm::vec3(0), 0.25f, 4));
    KnnOptions o;
    o.k = 16;
    o.defines = {{"KNN_MAX_EXAMINED", "200000"}};
    const auto q = uniformQueries(1, glm::vec3(0.3f), glm::vec3(0.45f), 0.5f, 34);
    const auto r = runKnnQueries(map, q, o);
    if (!r[0].truncated) {
        EXPECT_TRUE(knnMatchesBruteForce(map, q[0], o, r[0]));
    }
}

TEST(KnnGpuHardCases, CellBudgetEndsSearchesInHugeEmptyGrids) {
    // Two photons in opposite corners of a 24³ grid: a search from the centre with an
    // unbounded radius visits all 13824 cells, within KNN_MAX_CELLS; with a budget of
    // 2000 cells it stops early and says so.
    const std::vector<gpu::GpuPhoton> photons = {
        makePhoton(glm::vec3(0.001f), glm::vec3(1), glm::vec3(0, 0, -1), 0),
        makePhoton(glm::vec3(0.999f), glm::vec3(2), glm::vec3(0, 0, -1), 0)};
    KnnPhotonMap map(photons, cubeGrid(glm::vec3(0), 1.0f / 24, 24));
    const std::vector<KnnQuery> queries = {queryAt(glm::vec3(0.5f), 1e18f)};
    KnnOptions o;
    o.k = 3;
    auto r = expectKnnMatches(map, queries, o);
    EXPECT_EQ(r[0].count, 2u);
    o.defines = {{"KNN_MAX_CELLS", "2000"}};
    r = runKnnQueries(map, queries, o);
    EXPECT_TRUE(r[0].truncated);
    expectValidResult(map, queries[0], o.k, r[0]);
}

TEST(KnnGpuHardCases, SmallPhotonBudgetKeepsAValidApproximation) {
    const auto photons = uniformPhotons(20000, glm::vec3(0), glm::vec3(1), 31);
    KnnPhotonMap map(photons, gridOver(photons, 0.075f));
    const auto queries = uniformQueries(128, glm::vec3(0), glm::vec3(1), 0.25f, 32);
    KnnOptions o;
    o.k = 16;
    o.defines = {{"KNN_MAX_EXAMINED", "32"}};
    const auto r = runKnnQueries(map, queries, o);
    size_t truncated = 0;
    for (size_t q = 0; q < queries.size(); ++q) {
        truncated += r[q].truncated;
        expectValidResult(map, queries[q], o.k, r[q]);
        if (!r[q].truncated) {
            EXPECT_TRUE(knnMatchesBruteForce(map, queries[q], o, r[q]));
        }
    }
    EXPECT_GT(truncated, 100u);
}

TEST(KnnGpuHardCases, QueriesAndPhotonsExactlyOnCellBoundaries) {
    // Photons on a lattice of half cells (every one on a cell face, some on the far
    // face of the grid), queries on cell corners, faces and edges: distances tie
    // exactly, so this checks the tie rule. Equal powers keep the estimate tie-proof.
    std::vector<gpu::GpuPhoton> photons;
    for (int z = 0; z <= 8; ++z)
        for (int y = 0; y <= 8; ++y)
            for (int x = 0; x <= 8; ++x)
                photons.push_back(makePhoton(glm::vec3(x, y, z) * 0.125f,
                                             glm::vec3(1e-3f), glm::vec3(0, 0, -1), 0));
    KnnPhotonMap map(photons, gridOver(photons, 0.25f));
    EXPECT_EQ(map.grid().dims.x, 4u);
    std::vector<KnnQuery> queries;
    for (int z = 0; z <= 4; ++z)
        for (int y = 0; y <= 4; ++y)
            for (int x = 0; x <= 4; ++x) {
                queries.push_back(queryAt(glm::vec3(x, y, z) * 0.25f, 0.6f));
                queries.push_back(
                    queryAt(glm::vec3(x * 0.25f, y * 0.25f + 0.125f, z * 0.25f), 0.6f));
            }
    for (uint32_t k : {1u, 7u, 27u, uint32_t(KNN_MAX_K)}) {
        KnnOptions o;
        o.k = k;
        expectKnnMatches(map, queries, o);
        o.coneFilter = true;
        expectKnnMatches(map, queries, o);
    }
}

}  // namespace pf::test
