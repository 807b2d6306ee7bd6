// The CPU twin of shaders/lib/bvh_traverse.glsl: the same traversal of the same wide
// BVH (Bvh::wide, decoded boxes, sorting network, stack order, pop culling, leaves
// ending at v0.w == 1), slab test with the same padding, and the watertight test of
// ray_triangle_reference.h, so its answers are the GPU's bit for bit (same triangle,
// same t). Tests use it to check the builder and the traversal logic against
// bruteForceClosest() without a GPU, and the GPU against it; the renderer does not.
#pragma once

#include <glm/glm.hpp>
#include <span>

#include "bvh/bvh.h"

namespace pf {

// `triangles` in leaf order (reorderTriangles()); GpuHit.triangle indexes it.
// Closest: triangle == NO_HIT (t = tmax) on a miss; ties may report either triangle.
gpu::GpuHit traverseClosest(const Bvh& bvh, std::span<const gpu::GpuTriangle> triangles,
                            glm::vec3 origin, glm::vec3 direction, float tmin,
                            float tmax);
bool traverseAny(const Bvh& bvh, std::span<const gpu::GpuTriangle> triangles,
                 glm::vec3 origin, glm::vec3 direction, float tmin, float tmax);

}  // namespace pf
