// The CPU BVH build: binned surface-area heuristic over triangle centroids (Wald,
// "On fast Construction of SAH-based Bounding Volume Hierarchies", 2007), producing
// the binary tree of bvh.h, then collapsed into the 4-wide tree the GPU traverses
// (bvh_wide.h). Used at scene load; traversed by shaders/lib/bvh_traverse.glsl.
//
// | option           | default | meaning                                               |
// | bins             | 16      | centroid bins per axis and node (2 .. 256)            |
// | maxLeafSize      | 4       | a node with more triangles is always split (1 .. 255) |
// | traversalCost    | 1       | SAH cost of visiting a node                           |
// | intersectionCost | 1       | SAH cost of one triangle test                         |
// | maxDepth         | BVH_MAX_DEPTH | depth cap, root = 1 (2 .. BVH_MAX_DEPTH)        |
// | threads          | 0       | build threads; 0: one a hardware thread               |
//
// Splits: the cheapest binned SAH split over the three axes; a node of at most 16
// triangles weighs instead every split of its centroids sorted on each axis (exact SAH,
// equal costs broken towards the even split), which is cheaper than binning at that
// size and as good or better. A node of at most maxLeafSize triangles becomes a leaf
// when that is cheaper, one triangle always.
// Where SAH cannot split (all centroids in one point, zero-area or unbounded boxes, no
// bin boundary between centroids) the node is split at the median by count.
//
// Depth: the binary depth stays below BVH_STACK_SIZE, which is what lets the wide
// collapse bound the GLSL stack (bvh_wide.h, "Stack bound"). When the levels left under
// a node would not leave room for a balanced split of what it holds into maxLeafSize
// leaves, with one level of slack, the builder stops using SAH there and splits by count
// median, which halves the node each level; so leaves stay at most maxLeafSize and the
// depth at most maxDepth even on inputs that make SAH peel one triangle per level (sizes
// 2^-i). A node at the cap becomes a leaf whatever it holds; with the rule above that
// happens only when n > maxLeafSize * 2^(maxDepth - 1), never at the default cap.
//
// Robustness: degenerate triangles (zero area, all in one point, collinear) build like
// any other; coordinates from 1e-30 to 1e30 are fine (areas and bins in double).
// Triangles with a non-finite coordinate get a point box at the origin: traversal
// still visits them there, and the watertight test never reports them as hit.
// Empty input gives an empty BVH (no nodes); traversal then misses everything.
//
// Cost: O(n log n), one index array partitioned in place, no allocation per node;
// about a second per million triangles on one core (tests/unit/bvh).
//
// Threads: the top of the tree is built serially until nodes hold fewer than
// n / (8 threads) triangles (at least 4096); those subtrees are built by a pool of
// threads, each on its own range of the index array and into its own nodes, and the
// nodes are then numbered as the serial build numbers them. So the tree is the same,
// node for node, for any thread count (tests/unit/bvh checks it). Below 65536
// triangles the build is serial.
#pragma once

#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "bvh/bvh.h"

namespace pf {

struct BvhBuildOptions {
    int bins = 16;
    int maxLeafSize = 4;
    float traversalCost = 1.0f;
    float intersectionCost = 1.0f;
    int maxDepth = BVH_MAX_DEPTH;
    int threads = 0;
};

// `positions` holds three vertices per triangle. Throws std::invalid_argument when its
// size is not a multiple of 3, the count exceeds 2^31, or an option is out of range.
Bvh buildBvh(std::span<const glm::vec3> positions, const BvhBuildOptions& options = {});

// The triangles in leaf order (slot i holds original triangle bvh.triangleOrder[i]),
// ready to upload as the TRIANGLES buffer: v0.w = 1 on the last triangle of each leaf
// (leafEnds()), where the traversal stops a leaf, 0 elsewhere.
std::vector<gpu::GpuTriangle> reorderTriangles(std::span<const glm::vec3> positions,
                                               const Bvh& bvh);

// Per leaf slot: true for the last triangle of its leaf.
std::vector<bool> leafEnds(const Bvh& bvh);

// Any per-triangle array in leaf order, for the buffers that parallel TRIANGLES.
template <typename T>
std::vector<T> permuteToLeafOrder(std::span<const T> perTriangle, const Bvh& bvh) {
    std::vector<T> out;
    out.reserve(bvh.triangleOrder.size());
    for (uint32_t original : bvh.triangleOrder) out.push_back(perTriangle[original]);
    return out;
}

}  // namespace pf
