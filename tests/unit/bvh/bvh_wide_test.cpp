// The 4-wide BVH collapsed from the binary one (worker/bvh/bvh_wide.h): structure
// (validateBvh checks it beside the binary tree in every builder test), how wide it
// comes out, the leaf-end marks the traversal relies on, and the stack bound on a
// tree built to break it.
#include "bvh/bvh_wide.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bvh/bvh_builder.h"
#include "bvh/bvh_traverse_reference.h"
#include "bvh/bvh_validate.h"
#include "support/bvh/hit_compare.h"
#include "support/bvh/test_meshes.h"
#include "support/bvh/test_trees.h"

namespace pf {
namespace {

using test::Positions;
using test::RayQuery;

using test::joinedErrors;

double meanChildren(const WideBvh& wide) {
    size_t children = 0;
    for (const gpu::GpuWideBvhNode& n : wide.nodes)
        for (int i = 0; i < BVH_WIDTH; ++i) children += n.child[i] != BVH_NO_CHILD;
    return double(children) / double(wide.nodes.size());
}

TEST(BvhWide, CollapseKeepsTheBinaryLeavesAndFillsNodes) {
    for (size_t count : {2000u, 50000u}) {
        const Positions soup = test::randomSoup(count, count + 5);
        const Bvh bvh = buildBvh(soup);
        const auto errors = validateBvh(bvh, soup);
        ASSERT_TRUE(errors.empty()) << joinedErrors(errors);
        // The same leaves as the binary tree, each once.
        std::vector<std::pair<uint32_t, uint32_t>> binaryLeaves, wideLeaves;
        for (const gpu::GpuBvhNode& n : bvh.nodes)
            if (gpu::floatToBits(n.boundsMax.w) != 0)
                binaryLeaves.emplace_back(gpu::floatToBits(n.boundsMin.w),
                                          gpu::floatToBits(n.boundsMax.w));
        for (const gpu::GpuWideBvhNode& n : bvh.wide.nodes)
            for (int i = 0; i < BVH_WIDTH; ++i)
                if (isWideLeaf(n.child[i]))
                    wideLeaves.emplace_back(wideLeafFirst(n.child[i]), wideLeafCount(n, i));
        std::sort(binaryLeaves.begin(), binaryLeaves.end());
        std::sort(wideLeaves.begin(), wideLeaves.end());
        EXPECT_EQ(binaryLeaves, wideLeaves);
        // Nearly full nodes and about half the depth: n - 1 binary interior nodes
        // become about (n - 1) / 3 wide ones.
        const double mean = meanChildren(bvh.wide);
        std::printf("%zu triangles: binary depth %d, %zu nodes; wide depth %d, %zu nodes, "
                    "%.2f children a node, stack need %d\n",
                    count, bvh.depth, bvh.nodes.size(), bvh.wide.depth, bvh.wide.nodes.size(),
                    mean, bvh.wide.stackNeed);
        EXPECT_GT(mean, 3.0);  // leaves are never opened, so nodes near them hold fewer
        EXPECT_LT(bvh.wide.depth, bvh.depth * 2 / 3 + 2);
        EXPECT_LE(bvh.wide.stackNeed, BVH_STACK_SIZE);
    }
}

TEST(BvhWide, SmallTreesAndTheEmptyOne) {
    EXPECT_TRUE(buildBvh({}).wide.nodes.empty());
    // One triangle: the binary root is a leaf; the wide root holds it as its only child.
    const Positions one = test::randomSoup(1, 3);
    const Bvh bvh = buildBvh(one);
    ASSERT_EQ(bvh.wide.nodes.size(), 1u);
    EXPECT_TRUE(isWideLeaf(bvh.wide.nodes[0].child[0]));
    EXPECT_EQ(bvh.wide.nodes[0].child[1], BVH_NO_CHILD);
    EXPECT_EQ(bvh.wide.stackNeed, 0);
    EXPECT_TRUE(validateBvh(bvh, one).empty()) << joinedErrors(validateBvh(bvh, one));
    for (size_t count : {2u, 3u, 5u, 9u}) {
        const Positions p = test::randomSoup(count, count);
        const Bvh b = buildBvh(p, {.maxLeafSize = 1});
        EXPECT_TRUE(validateBvh(b, p).empty()) << count << joinedErrors(validateBvh(b, p));
    }
}

TEST(BvhWide, TheLastTriangleOfEachLeafIsMarked) {
    const Positions soup = test::randomSoup(3000, 41);
    for (const BvhBuildOptions& o : {BvhBuildOptions{}, BvhBuildOptions{.maxLeafSize = 1},
                                     BvhBuildOptions{.maxLeafSize = 16}}) {
        const Bvh bvh = buildBvh(soup, o);
        const auto triangles = reorderTriangles(soup, bvh);
        std::vector<bool> expected(triangles.size(), false);
        for (const gpu::GpuWideBvhNode& n : bvh.wide.nodes)
            for (int i = 0; i < BVH_WIDTH; ++i)
                if (isWideLeaf(n.child[i])) expected[wideLeafFirst(n.child[i]) + wideLeafCount(n, i) - 1] = true;
        size_t wrong = 0;
        for (size_t i = 0; i < triangles.size(); ++i) {
            wrong += (triangles[i].v0.w == 1.0f) != expected[i];
            wrong += triangles[i].v0.w != 0.0f && triangles[i].v0.w != 1.0f;
            wrong += triangles[i].v1.w != 0.0f || triangles[i].v2.w != 0.0f;
        }
        EXPECT_EQ(wrong, 0u);
    }
}

TEST(BvhWide, CollapseHoldsTheStackBoundOnATreeBuiltToBreakIt) {
    const test::Caterpillar c = test::caterpillar(BVH_MAX_DEPTH - 2);
    ASSERT_EQ(c.bvh.depth, BVH_MAX_DEPTH);
    const auto errors = validateBvh(c.bvh, c.positions);
    ASSERT_TRUE(errors.empty()) << joinedErrors(errors);
    EXPECT_LE(c.bvh.wide.stackNeed, BVH_STACK_SIZE);
    std::printf("caterpillar: binary depth %d, wide depth %d, %.2f children a node, stack need %d\n",
                c.bvh.depth, c.bvh.wide.depth, meanChildren(c.bvh.wide), c.bvh.wide.stackNeed);
    // Rays through every box, nearest triangle deepest, and random ones; the
    // reference traversal checks each push against BVH_STACK_SIZE.
    const auto triangles = reorderTriangles(c.positions, c.bvh);
    const std::vector<RayQuery> rays = test::caterpillarRays(7);
    std::vector<gpu::GpuHit> closest;
    std::vector<uint32_t> any;
    for (const RayQuery& r : rays) {
        closest.push_back(traverseClosest(c.bvh, triangles, r.origin, r.direction, r.tmin, r.tmax));
        any.push_back(traverseAny(c.bvh, triangles, r.origin, r.direction, r.tmin, r.tmax));
    }
    const test::HitReport report = test::compareHits(rays, closest, any, triangles, test::kExactHits);
    EXPECT_EQ(report.failures, 0u) << report.summary();
    EXPECT_GE(report.hits, 100u);
}

}  // namespace
}  // namespace pf
