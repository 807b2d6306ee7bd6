#include "bvh/bvh_traverse_reference.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "bvh/ray_triangle_reference.h"

namespace pf {
namespace {

// 1 + 10 ulp >= 1 + 2*gamma(8): BVH_SLAB_PADDING in shaders/lib/bvh_traverse.glsl.
constexpr float kSlabPadding = 1.0000012f;

struct BoxRay {
    glm::vec3 origin;
    glm::vec3 invDir;     // 1 on parallel axes
    glm::bvec3 parallel;  // direction component 0 (or below FLT_MIN)
};

BoxRay makeBoxRay(glm::vec3 origin, glm::vec3 direction) {
    BoxRay r;
    r.origin = origin;
    for (int k = 0; k < 3; ++k) {
        r.parallel[k] =
            !(std::fabs(direction[k]) >= FLT_MIN) && !std::isnan(direction[k]);
        r.invDir[k] = r.parallel[k] ? 1.0f : 1.0f / direction[k];
    }
    return r;
}

bool hitBox(const BoxRay& r, const gpu::GpuBvhNode& node, float tmin, float tmax,
            float& tEntry) {
    float tNear = tmin, tFar = tmax;
    for (int k = 0; k < 3; ++k) {
        const float t0 = (node.boundsMin[k] - r.origin[k]) * r.invDir[k];
        const float t1 = (node.boundsMax[k] - r.origin[k]) * r.invDir[k];
        if (r.parallel[k]) {
            // The slab holds the whole line when the origin is inside it, else none.
            if (!(t0 <= 0.0f && t1 >= 0.0f)) return false;
            continue;
        }
        tNear = std::max(tNear, std::min(t0, t1));
        tFar = std::min(tFar, std::max(t0, t1));
    }
    tEntry = tNear;
    return tNear <= tFar * kSlabPadding;
}

uint32_t offsetOf(const gpu::GpuBvhNode& n) { return gpu::floatToBits(n.boundsMin.w); }
uint32_t countOf(const gpu::GpuBvhNode& n) { return gpu::floatToBits(n.boundsMax.w); }

// Visits leaves in the GLSL's order (nearer child first when `ordered`); `leaf`
// returns true to stop. tmax() is re-read at every box, as the closest hit narrows it.
template <typename Leaf, typename Tmax>
void traverse(const Bvh& bvh, const BoxRay& ray, float tmin, Tmax tmax, bool ordered,
              Leaf leaf) {
    if (bvh.nodes.empty()) return;
    float tEntry;
    if (!hitBox(ray, bvh.nodes[0], tmin, tmax(), tEntry)) return;
    uint32_t stack[BVH_STACK_SIZE];
    uint32_t top = 0;
    uint32_t node = 0;
    while (true) {
        const gpu::GpuBvhNode& n = bvh.nodes[node];
        const uint32_t offset = offsetOf(n), count = countOf(n);
        if (count == 0) {
            float tLeft = 0, tRight = 0;
            const bool hitLeft = hitBox(ray, bvh.nodes[offset], tmin, tmax(), tLeft);
            const bool hitRight =
                hitBox(ray, bvh.nodes[offset + 1], tmin, tmax(), tRight);
            if (hitLeft && hitRight) {
                const bool leftFirst = !ordered || tLeft <= tRight;
                if (top < BVH_STACK_SIZE) stack[top++] = leftFirst ? offset + 1 : offset;
                node = leftFirst ? offset : offset + 1;
                continue;
            }
            if (hitLeft || hitRight) {
                node = hitLeft ? offset : offset + 1;
                continue;
            }
        } else if (leaf(offset, count)) {
            return;
        }
        if (top == 0) break;
        node = stack[--top];
    }
}

}  // namespace

gpu::GpuHit traverseClosest(const Bvh& bvh, std::span<const gpu::GpuTriangle> triangles,
                            glm::vec3 origin, glm::vec3 direction, float tmin,
                            float tmax) {
    const RayShear shear = makeRayShear(origin, direction);
    gpu::GpuHit best{tmax, NO_HIT, 0.0f, 0.0f};
    traverse(
        bvh, makeBoxRay(origin, direction), tmin, [&] { return best.t; }, true,
        [&](uint32_t offset, uint32_t count) {
            for (uint32_t i = offset; i < offset + count; ++i) {
                const gpu::GpuTriangle& tri = triangles[i];
                TriangleHit h;
                if (intersectTriangle(shear, glm::vec3(tri.v0), glm::vec3(tri.v1),
                                      glm::vec3(tri.v2), tmin, best.t, h) &&
                    (h.t < best.t || best.triangle == NO_HIT))
                    best = {h.t, i, h.b1, h.b2};
            }
            return false;
        });
    return best;
}

bool traverseAny(const Bvh& bvh, std::span<const gpu::GpuTriangle> triangles,
                 glm::vec3 origin, glm::vec3 direction, float tmin, float tmax) {
    const RayShear shear = makeRayShear(origin, direction);
    bool found = false;
    traverse(
        bvh, makeBoxRay(origin, direction), tmin, [&] { return tmax; }, false,
        [&](uint32_t offset, uint32_t count) {
            for (uint32_t i = offset; i < offset + count; ++i) {
                const gpu::GpuTriangle& tri = triangles[i];
                TriangleHit h;
                if (intersectTriangle(shear, glm::vec3(tri.v0), glm::vec3(tri.v1),
                                      glm::vec3(tri.v2), tmin, tmax, h))
                    return found = true;
            }
            return false;
        });
    return found;
}

}  // namespace pf
