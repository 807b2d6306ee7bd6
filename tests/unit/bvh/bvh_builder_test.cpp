#include "bvh/bvh_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bvh/bvh_validate.h"
#include "support/bvh/test_meshes.h"
#include "support/bvh/test_trees.h"

namespace pf {
namespace {

using test::Positions;

using test::joinedErrors;

// Builds and checks every invariant; returns the BVH for further checks.
Bvh buildValid(const Positions& p, const BvhBuildOptions& options = {}) {
    Bvh bvh = buildBvh(p, options);
    const auto errors = validateBvh(bvh, p, options.maxDepth);
    EXPECT_TRUE(errors.empty()) << joinedErrors(errors);
    EXPECT_LE(bvh.depth, options.maxDepth);
    return bvh;
}

Positions repeated(glm::vec3 a, glm::vec3 b, glm::vec3 c, size_t count) {
    Positions p;
    for (size_t i = 0; i < count; ++i) p.insert(p.end(), {a, b, c});
    return p;
}

TEST(BvhBuilder, RandomSoupsAreValidForEveryOption) {
    const BvhBuildOptions variants[] = {
        {},
        {.bins = 32},
        {.bins = 2},
        {.maxLeafSize = 1},
        {.maxLeafSize = 8},
        {.traversalCost = 0.0f},
        {.traversalCost = 8.0f, .intersectionCost = 0.5f}};
    for (size_t count : {1u, 2u, 3u, 5u, 17u, 100u, 1000u, 20000u})
        for (const BvhBuildOptions& o : variants) {
            SCOPED_TRACE(::testing::Message() << count << " triangles, bins " << o.bins
                                              << ", leaf " << o.maxLeafSize);
            const Bvh bvh = buildValid(test::randomSoup(count, count * 7 + 1), o);
            EXPECT_LE(bvh.maxLeafSize, o.maxLeafSize);
            EXPECT_EQ(bvh.nodes.size(), size_t(2 * bvh.leafCount - 1));
        }
}

// Triangles under a node of the binary tree.
uint32_t trianglesUnder(const Bvh& bvh, uint32_t node) {
    const gpu::GpuBvhNode& n = bvh.nodes[node];
    const uint32_t count = gpu::floatToBits(n.boundsMax.w);
    if (count != 0) return count;
    const uint32_t child = gpu::floatToBits(n.boundsMin.w);
    return trianglesUnder(bvh, child) + trianglesUnder(bvh, child + 1);
}

double halfArea(glm::vec3 lo, glm::vec3 hi) {
    const glm::dvec3 e = glm::dvec3(hi) - glm::dvec3(lo);
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

// A node of at most 16 triangles weighs every split of its centroids sorted on each
// axis (bvh_builder.cpp, kExactSahMax): the root's split costs what the cheapest of
// those costs, found here by brute force.
TEST(BvhBuilder, SmallNodesTakeTheCheapestSplitOfTheSortedCentroids) {
    for (size_t count : {2u, 3u, 7u, 12u, 16u})
        for (uint64_t seed = 1; seed <= 20; ++seed) {
            SCOPED_TRACE(::testing::Message() << count << " triangles, seed " << seed);
            const Positions p = test::randomSoup(count, seed * 101 + count);
            const Bvh bvh = buildValid(p, {.maxLeafSize = 1});
            ASSERT_EQ(gpu::floatToBits(bvh.nodes[0].boundsMax.w), 0u);  // interior: one a leaf
            const uint32_t child = gpu::floatToBits(bvh.nodes[0].boundsMin.w);
            const double rootArea = halfArea(glm::vec3(bvh.nodes[0].boundsMin), glm::vec3(bvh.nodes[0].boundsMax));
            auto sideCost = [&](uint32_t node) {
                const gpu::GpuBvhNode& n = bvh.nodes[node];
                return halfArea(glm::vec3(n.boundsMin), glm::vec3(n.boundsMax)) * trianglesUnder(bvh, node);
            };
            const double built = (sideCost(child) + sideCost(child + 1)) / rootArea;
            double cheapest = INFINITY;
            for (int axis = 0; axis < 3; ++axis) {
                std::vector<uint32_t> order(count);
                for (uint32_t i = 0; i < count; ++i) order[i] = i;
                auto centroid = [&](uint32_t t) {
                    glm::vec3 lo = glm::min(p[3 * t], glm::min(p[3 * t + 1], p[3 * t + 2]));
                    glm::vec3 hi = glm::max(p[3 * t], glm::max(p[3 * t + 1], p[3 * t + 2]));
                    return (0.5f * lo + 0.5f * hi)[axis];
                };
                std::sort(order.begin(), order.end(),
                          [&](uint32_t a, uint32_t b) { return centroid(a) < centroid(b); });
                for (size_t s = 1; s < count; ++s) {
                    glm::vec3 llo(INFINITY), lhi(-INFINITY), rlo(INFINITY), rhi(-INFINITY);
                    for (size_t k = 0; k < count; ++k)
                        for (int v = 0; v < 3; ++v) {
                            const glm::vec3 q = p[3 * order[k] + v];
                            if (k < s) llo = glm::min(llo, q), lhi = glm::max(lhi, q);
                            else rlo = glm::min(rlo, q), rhi = glm::max(rhi, q);
                        }
                    cheapest =
                        std::min(cheapest, (halfArea(llo, lhi) * s + halfArea(rlo, rhi) * (count - s)) / rootArea);
                }
            }
            EXPECT_NEAR(built, cheapest, 1e-9 * cheapest);
        }
}

TEST(BvhBuilder, SahSeparatesAFarSmallCluster) {
    // 5000 triangles near 0 and 50 near 100: a count median would cut the big cluster;
    // SAH puts the small one in a child of its own at the root.
    const Positions p =
        test::concat(test::randomSoup(5000, 3, 1.0f, 0.05f),
                     test::transformed(test::randomSoup(50, 4), 0.01f, glm::vec3(100)));
    const Bvh bvh = buildValid(p);
    ASSERT_GT(bvh.nodes.size(), 3u);
    const uint32_t children = gpu::floatToBits(bvh.nodes[0].boundsMin.w);
    const float lowLeft = bvh.nodes[children].boundsMin.x;
    const float lowRight = bvh.nodes[children + 1].boundsMin.x;
    EXPECT_GT(std::max(lowLeft, lowRight), 99.0f);
    EXPECT_LT(std::min(lowLeft, lowRight), -0.9f);
}

TEST(BvhBuilder, EmptyInputGivesNoNodes) {
    const Bvh bvh = buildValid({});
    EXPECT_TRUE(bvh.nodes.empty());
    EXPECT_TRUE(bvh.triangleOrder.empty());
    EXPECT_EQ(bvh.leafCount, 0);
}

TEST(BvhBuilder, RejectsBadInput) {
    const Positions two(2, glm::vec3(0));
    EXPECT_THROW(buildBvh(two), std::invalid_argument);
    const Positions one = test::randomSoup(1, 1);
    EXPECT_THROW(buildBvh(one, {.bins = 1}), std::invalid_argument);
    EXPECT_THROW(buildBvh(one, {.maxLeafSize = 0}), std::invalid_argument);
    EXPECT_THROW(buildBvh(one, {.intersectionCost = 0.0f}), std::invalid_argument);
    EXPECT_THROW(buildBvh(one, {.traversalCost = std::nanf("")}), std::invalid_argument);
    EXPECT_THROW(buildBvh(one, {.maxDepth = BVH_MAX_DEPTH + 1}), std::invalid_argument);
}

TEST(BvhBuilder, OneTriangleIsOneLeaf) {
    const Bvh bvh = buildValid(test::randomSoup(1, 9));
    ASSERT_EQ(bvh.nodes.size(), 1u);
    EXPECT_EQ(bvh.depth, 1);
    EXPECT_EQ(bvh.leafCount, 1);
    EXPECT_EQ(bvh.maxLeafSize, 1);
}

TEST(BvhBuilder, IdenticalTrianglesSplitByCount) {
    const Bvh bvh = buildValid(repeated({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1000));
    EXPECT_LE(bvh.maxLeafSize, 4);
    EXPECT_LE(bvh.depth, 10);  // balanced: ceil(log2(1000 / 4)) + 1 = 9
}

TEST(BvhBuilder, HundredThousandTrianglesInOnePoint) {
    const glm::vec3 p(0.3f, -2.0f, 7.0f);
    const Bvh bvh = buildValid(repeated(p, p, p, 100000));
    EXPECT_LE(bvh.maxLeafSize, 4);
    EXPECT_LE(bvh.depth, 17);
}

TEST(BvhBuilder, ZeroAreaTrianglesOnALine) {
    Positions p;
    for (int i = 0; i < 5000; ++i) {
        const float x = float(i % 97) * 0.37f;
        p.insert(p.end(), {{x, 1, 2}, {x + 0.5f, 1, 2}, {x + 0.25f, 1, 2}});
    }
    const Bvh bvh = buildValid(p);
    EXPECT_LE(bvh.maxLeafSize, 4);
    EXPECT_LE(bvh.depth, 20);
}

TEST(BvhBuilder, HugeAndTinyCoordinatesMixed) {
    Positions p = test::transformed(test::randomSoup(2000, 5), 1e-3f);
    p = test::concat(p, test::transformed(test::randomSoup(2000, 6), 1e4f));
    p = test::concat(
        p, test::transformed(test::randomSoup(200, 7), 1e-30f, glm::vec3(1e-29f)));
    p = test::concat(p, test::transformed(test::randomSoup(200, 8), 1e30f));
    p = test::concat(p, test::transformed(test::randomSoup(50, 9), 1e37f));
    const Bvh bvh = buildValid(p);
    EXPECT_LE(bvh.maxLeafSize, 4);
}

TEST(BvhBuilder, NonFiniteTrianglesArePlacedOnce) {
    const float inf = std::numeric_limits<float>::infinity();
    Positions p = test::randomSoup(300, 10);
    p[4] = glm::vec3(std::nanf(""), 0, 0);
    p[10] = glm::vec3(inf, 1, 1);
    p[20] = glm::vec3(0, -inf, 1);
    const Bvh bvh = buildValid(p);
    EXPECT_LE(bvh.maxLeafSize, 4);
}

// Inputs on which SAH alone builds deep trees: it prefers peeling off one triangle
// per level. The depth cap must hold, and without costing leaf size while the input
// fits 4 * 2^(cap - 1) leaves.
void expectDepthCapHolds(const char* name, const Positions& p, int bins = 16) {
    for (int cap : {BVH_MAX_DEPTH, 12, 10}) {
        SCOPED_TRACE(::testing::Message() << name << ", cap " << cap);
        const Bvh bvh = buildValid(p, {.bins = bins, .maxDepth = cap});
        std::printf("%s, cap %d: depth %d, largest leaf %d\n", name, cap, bvh.depth,
                    bvh.maxLeafSize);
        EXPECT_LE(bvh.depth, cap);
        EXPECT_LE(bvh.maxLeafSize, 4);
    }
    // Below what a balanced tree needs, the cap still holds and leaves take the rest.
    const Bvh tight = buildValid(p, {.bins = bins, .maxDepth = 4});
    EXPECT_LE(tight.depth, 4);
    EXPECT_GT(tight.maxLeafSize, 4);
}

TEST(BvhBuilder, DepthCapHoldsOnGeometricallyGrowingSpacing) {
    // 120 small triangles at x = 2^i, two bins: the farthest sits alone in the upper
    // bin at every level and SAH takes it, so SAH alone would go 120 deep.
    Positions p;
    for (int i = 0; i < 120; ++i) {
        const float x = std::ldexp(1.0f, i);
        p.insert(p.end(), {{x, 0, 0}, {x + 0.5f, 0, 0}, {x, 0.5f, 0.5f}});
    }
    expectDepthCapHolds("spacing 2^i", p, 2);
}

TEST(BvhBuilder, DepthCapHoldsOnGeometricallyShrinkingTriangles) {
    // Nested triangles of sizes 2^-i at one corner.
    Positions p;
    for (int i = 0; i < 1000; ++i) {
        const float s = std::ldexp(1.0f, -(i % 120));  // down to 7.5e-37, still normal
        p.insert(p.end(), {{0, 0, 0}, {s, 0, 0}, {0, s, s}});
    }
    expectDepthCapHolds("sizes 2^-i", p);
}

TEST(BvhBuilder, ReorderedTrianglesFollowTheLeafOrder) {
    const Positions p = test::randomSoup(500, 11);
    const Bvh bvh = buildValid(p);
    const auto triangles = reorderTriangles(p, bvh);
    ASSERT_EQ(triangles.size(), 500u);
    std::vector<uint32_t> ids(500);
    for (uint32_t i = 0; i < 500; ++i) ids[i] = i;
    const auto permuted = permuteToLeafOrder(std::span<const uint32_t>(ids), bvh);
    for (size_t slot = 0; slot < triangles.size(); ++slot) {
        const uint32_t t = bvh.triangleOrder[slot];
        EXPECT_EQ(permuted[slot], t);
        EXPECT_EQ(glm::vec3(triangles[slot].v0), p[3 * t]);
        EXPECT_EQ(glm::vec3(triangles[slot].v2), p[3 * t + 2]);
        EXPECT_EQ(triangles[slot].v1.w, 0.0f);
    }
}

// The threaded build gives the serial build's tree node for node, whatever the thread
// count: same nodes (bit for bit), same triangle order, same statistics.
TEST(BvhBuilder, ThreadedBuildIsTheSerialTreeNodeForNode) {
    for (size_t count : {65536u, 200000u}) {
        const Positions p = test::randomSoup(count, count + 3, 10.0f, 0.1f);
        const Bvh serial = buildValid(p, {.threads = 1});
        for (int threads : {2, 3, 8}) {
            SCOPED_TRACE(::testing::Message() << count << " triangles, " << threads << " threads");
            const Bvh threaded = buildValid(p, {.threads = threads});
            ASSERT_EQ(threaded.nodes.size(), serial.nodes.size());
            EXPECT_EQ(std::memcmp(threaded.nodes.data(), serial.nodes.data(),
                                  serial.nodes.size() * sizeof(serial.nodes[0])),
                      0);
            EXPECT_EQ(threaded.triangleOrder, serial.triangleOrder);
            EXPECT_EQ(threaded.leafCount, serial.leafCount);
            EXPECT_EQ(threaded.depth, serial.depth);
            EXPECT_EQ(threaded.maxLeafSize, serial.maxLeafSize);
            ASSERT_EQ(threaded.wide.nodes.size(), serial.wide.nodes.size());
            EXPECT_EQ(std::memcmp(threaded.wide.nodes.data(), serial.wide.nodes.data(),
                                  serial.wide.nodes.size() * sizeof(serial.wide.nodes[0])),
                      0);
        }
    }
}

TEST(BvhBuilder, BuildsAMillionTrianglesInSeconds) {
    const Positions p = test::randomSoup(1000000, 12, 10.0f, 0.1f);
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpuStart = std::clock();
    const Bvh bvh = buildBvh(p);
    const double cpuSeconds = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    RecordProperty("build_seconds", std::to_string(seconds));
    std::printf(
        "buildBvh: 10^6 triangles in %.2f s (%.2f s of CPU), %zu nodes, depth %d\n",
        seconds, cpuSeconds, bvh.nodes.size(), bvh.depth);
    const auto errors = validateBvh(bvh, p);
    EXPECT_TRUE(errors.empty()) << joinedErrors(errors);
    // Generous: about 1 s on one core of the CI machine; fails only on a pathology.
    EXPECT_LT(seconds, 20.0);
}

}  // namespace
}  // namespace pf
