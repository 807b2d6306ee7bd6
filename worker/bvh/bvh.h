// A bounding volume hierarchy over the scene's triangles in the GPU layout
// (GpuBvhNode, shaders/shared/types.h). Built on the CPU by buildBvh()
// (bvh_builder.h), traversed in GLSL by shaders/lib/bvh_traverse.glsl.
#pragma once

#include <cstdint>
#include <vector>

#include "gl/gpu_types.h"

namespace pf {

struct Bvh {
    std::vector<gpu::GpuBvhNode> nodes;    // node 0 is the root
    std::vector<uint32_t> triangleOrder;   // leaf slot -> original triangle index
    int depth = 0;                         // longest root-to-leaf path (root = 1)
    int leafCount = 0;
    int maxLeafSize = 0;
};

}  // namespace pf
