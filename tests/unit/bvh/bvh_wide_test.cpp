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
#include "unit/bvh/hit_compare.h"
#include "unit/bvh/test_meshes.h"

namespace pf {
namespace {

using test::Positions;
using test::RayQuery;

std::string joined(const std::vector<std::string>& errors) {
    std::string s;
    for (const std::string& e : errors) s += "\n  " + e;
    return s;
}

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
        ASSERT_TRUE(errors.empty()) << joined(errors);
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
    EXPECT_TRUE(validateBvh(bvh, one).empty()) << joined(validateBvh(bvh, one));
    for (size_t count : {2u, 3u, 5u, 9u}) {
        const Positions p = test::randomSoup(count, count);
        const Bvh b = buildBvh(p, {.maxLeafSize = 1});
        EXPECT_TRUE(validateBvh(b, p).empty()) << count << joined(validateBvh(b, p));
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

// A caterpillar: spine node j has a pair of leaves (a node of two) on one side and
// the rest of the spine on the other, 58 levels, so the binary tree is at the depth
// cap. Level j lives at scale s = 2^-j, its pair in x in [s/2, s], the rest of the
// spine inside [0, s/2]^3, so the pair's box is the larger and the greedy collapse
// opens it first: full nodes {pair, pair, next pair, spine two levels down} would
// need 3 stack entries every 2 binary levels (87 here); the collapse must hold it to
// BVH_STACK_SIZE. A ray along +x from x = -1 meets the deepest level first, so the
// closest-hit traversal pushes on every level before it gets there.
struct Caterpillar {
    Bvh bvh;
    Positions positions;
};

Caterpillar caterpillar(int levels) {
    Caterpillar c;
    auto& nodes = c.bvh.nodes;
    nodes.resize(1);
    std::vector<int> depth{1};
    std::vector<std::pair<uint32_t, int>> leaves;  // (node, level), in slot order
    uint32_t spine = 0;
    for (int j = 0; j < levels; ++j) {
        const uint32_t pair = static_cast<uint32_t>(nodes.size());  // (side, next spine)
        nodes.resize(nodes.size() + 4);
        depth.resize(nodes.size());
        nodes[spine].boundsMin.w = gpu::bitsToFloat(pair);
        nodes[spine].boundsMax.w = gpu::bitsToFloat(0u);
        nodes[pair].boundsMin.w = gpu::bitsToFloat(pair + 2);  // side: two leaves
        nodes[pair].boundsMax.w = gpu::bitsToFloat(0u);
        depth[pair] = depth[pair + 1] = depth[spine] + 1;
        depth[pair + 2] = depth[pair + 3] = depth[spine] + 2;
        leaves.emplace_back(pair + 2, j);
        leaves.emplace_back(pair + 3, j);
        spine = pair + 1;
    }
    leaves.emplace_back(spine, levels);
    const uint32_t n = static_cast<uint32_t>(leaves.size());
    for (uint32_t k = 0; k < n; ++k) {
        const float s = std::ldexp(1.0f, -leaves[k].second);
        const glm::vec3 a(0.5f * s, 0, 0), b(s, k % 2 ? 0.5f * s : s, 0), d(0.5f * s, 0, s);
        c.positions.insert(c.positions.end(), {a, b, d});
        gpu::GpuBvhNode& leaf = nodes[leaves[k].first];
        leaf.boundsMin = glm::vec4(glm::min(a, glm::min(b, d)), gpu::bitsToFloat(k));
        leaf.boundsMax = glm::vec4(glm::max(a, glm::max(b, d)), gpu::bitsToFloat(1u));
        c.bvh.triangleOrder.push_back(k);
    }
    // Interior boxes bottom-up (children follow their parents).
    for (size_t i = nodes.size(); i-- > 0;) {
        if (gpu::floatToBits(nodes[i].boundsMax.w) != 0) continue;
        const uint32_t first = gpu::floatToBits(nodes[i].boundsMin.w);
        const glm::vec3 lo = glm::min(glm::vec3(nodes[first].boundsMin), glm::vec3(nodes[first + 1].boundsMin));
        const glm::vec3 hi = glm::max(glm::vec3(nodes[first].boundsMax), glm::vec3(nodes[first + 1].boundsMax));
        nodes[i].boundsMin = glm::vec4(lo, nodes[i].boundsMin.w);
        nodes[i].boundsMax = glm::vec4(hi, 0.0f);
    }
    c.bvh.depth = *std::max_element(depth.begin(), depth.end());
    c.bvh.leafCount = static_cast<int>(n);
    c.bvh.maxLeafSize = 1;
    c.bvh.wide = collapseToWide(nodes);
    return c;
}

TEST(BvhWide, CollapseHoldsTheStackBoundOnATreeBuiltToBreakIt) {
    const Caterpillar c = caterpillar(BVH_MAX_DEPTH - 2);
    ASSERT_EQ(c.bvh.depth, BVH_MAX_DEPTH);
    const auto errors = validateBvh(c.bvh, c.positions);
    ASSERT_TRUE(errors.empty()) << joined(errors);
    EXPECT_LE(c.bvh.wide.stackNeed, BVH_STACK_SIZE);
    std::printf("caterpillar: binary depth %d, wide depth %d, %.2f children a node, stack need %d\n",
                c.bvh.depth, c.bvh.wide.depth, meanChildren(c.bvh.wide), c.bvh.wide.stackNeed);
    // Rays along +x through every box (y = z = 0, the faces all boxes share), nearest
    // triangle deepest, and random ones; the reference traversal checks each push
    // against BVH_STACK_SIZE.
    const auto triangles = reorderTriangles(c.positions, c.bvh);
    test::TestRng rng(7);
    std::vector<RayQuery> rays;
    for (int i = 0; i < 100; ++i)
        rays.push_back({glm::vec3(-1.0f, 0.0f, 0.0f), std::ldexp(rng.uniform(), -int(rng.next() % 60)),
                        glm::vec3(1, 0, 0), 3e38f});
    for (const RayQuery& r : test::randomRays(500, 8, glm::vec3(-0.1f), glm::vec3(1.1f))) rays.push_back(r);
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
