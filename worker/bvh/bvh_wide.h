// The 4-wide BVH the GPU traverses (GpuWideBvhNode, shaders/shared/types.h),
// collapsed from the binned-SAH binary BVH of bvh_builder.h. buildBvh() calls it, so
// every Bvh carries both; the binary tree stays for validation and the tests.
//
// Collapse: bottom-up over the binary tree. Each binary interior node X gets the
// wide node it would become: start with its two children and, while fewer than
// BVH_WIDTH, open the interior candidate of largest surface area (the greedy rule of
// Wald, Benthin and Boulos, "Getting Rid of Packets", 2008, and Embree's BVH4 from
// binary builders), so the leaves and their triangle order are the binary tree's.
// Then the wide tree is laid out from the root, each node's interior children
// allocated next to each other, depth first.
//
// Stack bound: the traversal (lib/bvh_traverse.glsl) pushes all hit children but the
// one it enters, leaves included, so the most entries a ray below X can hold is
//   need(X) = (children of X - 1) + max over interior children c of need(c)
// (0 for none). A binary node at depth d (root = 1) may open a candidate only if
// need stays <= BVH_STACK_SIZE - (d - 1); two children always fit, because the binary
// depth is at most BVH_MAX_DEPTH < BVH_STACK_SIZE. So the root's need is at most
// BVH_STACK_SIZE on any input, and where that limit bites (trees near the depth cap)
// the collapse keeps fewer children, never drops an entry at run time.
//
// Boxes: each node's child boxes are quantised to 8 bits a plane against the node's
// box (GpuWideBvhNode): scale 2^e per axis, the least with 255 * 2^e >= the extent;
// each plane rounded outwards and then checked, and nudged, with the decoding
// arithmetic itself, so a decoded box always contains the child.
//
// Limits: fewer than 2^31 - 1 triangles (a leaf reference is BVH_LEAF_BIT | first);
// leaves of at most 255 triangles (BvhBuildOptions::maxLeafSize <= 255). A plane that
// decodes to a subnormal (boxes within ~1e-38 of 0 on an axis) may be flushed on a GPU,
// as the watertight test's products may (ray_triangle_reference.h, "Limits").
// A binary root that is itself a leaf gives one wide node with one child.
#pragma once

#include <cstdint>
#include <vector>

#include "gl/gpu_types.h"

namespace pf {

struct WideBvh {
    std::vector<gpu::GpuWideBvhNode> nodes;  // node 0 is the root; empty for no triangles
    int depth = 0;      // wide nodes on the longest root-to-leaf path (root = 1)
    int stackNeed = 0;  // most stack entries a traversal can hold (<= BVH_STACK_SIZE)
};

// `binary` is Bvh::nodes (GpuBvhNode, root 0, children after their parent).
WideBvh collapseToWide(const std::vector<gpu::GpuBvhNode>& binary);

// Whether a wide child reference is a leaf, the leaf's first triangle slot and count.
inline bool isWideLeaf(uint32_t ref) { return ref != BVH_NO_CHILD && (ref & BVH_LEAF_BIT); }
inline uint32_t wideLeafFirst(uint32_t ref) { return ref & ~BVH_LEAF_BIT; }
inline uint32_t wideLeafCount(const gpu::GpuWideBvhNode& n, int slot) {
    return (n.qz.z >> (8 * slot)) & 0xffu;
}

// The box of child `slot` as the traversal decodes it from the quantised planes:
// origin + q * 2^e per plane, in float, exactly as lib/bvh_traverse.glsl does. It
// contains the child's own box (the collapse checks it with this function).
struct WideChildBox {
    glm::vec3 lo, hi;
};
WideChildBox decodeChildBox(const gpu::GpuWideBvhNode& n, int slot);

}  // namespace pf
