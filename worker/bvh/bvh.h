// A bounding volume hierarchy over the scene's triangles: the binary tree of the
// binned-SAH build (GpuBvhNode) and the 4-wide tree collapsed from it (WideBvh,
// GpuWideBvhNode, bvh_wide.h) that the GPU traverses; both in shaders/shared/types.h.
// Built on the CPU by buildBvh() (bvh_builder.h), traversed in GLSL by
// shaders/lib/bvh_traverse.glsl.
#pragma once

#include <cstdint>
#include <vector>

#include "bvh/bvh_wide.h"
#include "gl/gpu_types.h"

namespace pf {

struct Bvh {
    std::vector<gpu::GpuBvhNode> nodes;    // binary; node 0 is the root
    std::vector<uint32_t> triangleOrder;   // leaf slot -> original triangle index
    int depth = 0;                         // longest root-to-leaf path (root = 1)
    int leafCount = 0;
    int maxLeafSize = 0;
    WideBvh wide;                          // what the GPU traverses; the same leaves
};

}  // namespace pf
