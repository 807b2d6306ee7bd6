// Queries per second of estimateRadianceKnn() (shaders/lib/knn.glsl) at 10^5 photons,
// k = 16 and 64: photons on a plane (the real case, grid chosen from the area, surface
// filter on) and in a cube (about 8 photons a cell). Disabled by default (it measures,
// it does not check); run with
//   knn_gpu_tests --gtest_also_run_disabled_tests --gtest_filter=*Throughput*
// Time is wall clock from dispatch to glFinish, best of three, after a warm-up run.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "gl/dispatch.h"
#include "knn_harness.h"

namespace pf::test {

namespace {

double queriesPerSecond(const KnnPhotonMap& map, const std::vector<KnnQuery>& queries,
                        uint32_t k) {
    KnnOptions o;
    o.k = k;
    runKnnEstimates(map, queries, o);  // compiles and warms up
    double best = 1e30;
    for (int run = 0; run < 3; ++run) {
        const auto start = std::chrono::steady_clock::now();
        runKnnEstimates(map, queries, o);
        gl::finish();
        best = std::min(
            best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                      .count());
    }
    return double(queries.size()) / best;
}

}  // namespace

TEST(KnnGpuThroughput, DISABLED_HundredThousandPhotons) {
    const size_t n = 100000;
    const auto plane = planePhotons(n, 0.0f, 61);
    Bounds b;
    for (const auto& p : plane) b.extend(glm::vec3(p.position));
    KnnPhotonMap planeMap(plane, choosePhotonGrid(b, 1.0, uint32_t(n)));
    const auto planeQueries =
        uniformQueries(16384, glm::vec3(0, 0, 0.5f), glm::vec3(1, 1, 0.5f), 0.05f, 62,
                       glm::vec3(0, 0, 1));
    const auto cube = uniformPhotons(n, glm::vec3(0), glm::vec3(1), 63);
    KnnPhotonMap cubeMap(cube, gridOver(cube, 0.043f));
    const auto cubeQueries = uniformQueries(16384, glm::vec3(0), glm::vec3(1), 0.2f, 64);
    for (uint32_t k : {16u, 64u}) {
        std::printf(
            "kNN estimate, %zu photons, k = %u: plane %.0f queries/s, cube %.0f "
            "queries/s\n",
            n, k, queriesPerSecond(planeMap, planeQueries, k),
            queriesPerSecond(cubeMap, cubeQueries, k));
    }
}

}  // namespace pf::test
