#include "bvh/bvh_traverse_reference.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

#include "bvh/ray_triangle_reference.h"
#include "common/check.h"

namespace pf {
namespace {

// 1 + 10 ulp >= 1 + 2*gamma(8): BVH_SLAB_PADDING in shaders/lib/bvh_traverse.glsl.
constexpr float kSlabPadding = 1.0000012f;
constexpr float kMissKey = std::numeric_limits<float>::infinity();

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

// The four child boxes of a wide node against [tmin, tmax], as hitChildren() in the
// GLSL: key[i] = entry distance of child i when the ray overlaps it, else +inf.
void hitChildren(const BoxRay& r, const gpu::GpuWideBvhNode& n, float tmin, float tmax,
                 float key[BVH_WIDTH]) {
    for (int i = 0; i < BVH_WIDTH; ++i) {
        const WideChildBox box = decodeChildBox(n, i);
        float nearAxis[3], farAxis[3];
        for (int k = 0; k < 3; ++k) {
            const float t0 = (box.lo[k] - r.origin[k]) * r.invDir[k];
            const float t1 = (box.hi[k] - r.origin[k]) * r.invDir[k];
            if (r.parallel[k]) {
                // The slab holds the whole line when the origin is inside it, else none.
                nearAxis[k] = std::max(t0, -t1) <= 0.0f ? -FLT_MAX : FLT_MAX;
                farAxis[k] = -nearAxis[k];
            } else {
                nearAxis[k] = std::min(t0, t1);
                farAxis[k] = std::max(t0, t1);
            }
        }
        const float tEntry = std::max(std::max(nearAxis[0], nearAxis[1]),
                                      std::max(nearAxis[2], tmin));
        const float tExit =
            std::min(std::min(farAxis[0], farAxis[1]), std::min(farAxis[2], tmax)) *
            kSlabPadding;
        key[i] = tEntry <= tExit && n.child[i] != BVH_NO_CHILD ? tEntry : kMissKey;
    }
}

void compareSwap(float key[], uint32_t ref[], int i, int j) {
    if (key[j] < key[i]) {
        std::swap(key[i], key[j]);
        std::swap(ref[i], ref[j]);
    }
}

// The GLSL's loop (traceClosest / traceAny in lib/bvh_traverse.glsl) step for step:
// a node pushes its hit children but the one it enters (nearest first when
// `ordered`, by the same sorting network), a leaf runs to its v0.w == 1 triangle,
// and an entry popped is skipped when its entry distance lies beyond tmax() (which
// the closest hit narrows). `leaf(first)` tests triangles from `first` and returns
// true to stop.
template <typename Leaf, typename Tmax>
void traverse(const Bvh& bvh, const BoxRay& ray, float tmin, Tmax tmax, bool ordered,
              Leaf leaf) {
    const auto& nodes = bvh.wide.nodes;
    if (nodes.empty()) return;
    uint32_t stackRef[BVH_STACK_SIZE];
    float stackT[BVH_STACK_SIZE];
    uint32_t top = 0;
    auto pop = [&]() -> uint32_t {
        while (top > 0) {
            --top;
            if (stackT[top] <= tmax() * kSlabPadding) return stackRef[top];
        }
        return BVH_NO_CHILD;
    };
    auto push = [&](uint32_t ref, float t) {
        PF_CHECK_LT(top, uint32_t(BVH_STACK_SIZE));  // the collapse guarantees it
        stackRef[top] = ref;
        stackT[top] = t;
        ++top;
    };
    uint32_t ref = 0;
    while (ref != BVH_NO_CHILD) {
        while (ref < BVH_LEAF_BIT) {
            const gpu::GpuWideBvhNode& n = nodes[ref];
            float key[BVH_WIDTH];
            hitChildren(ray, n, tmin, tmax(), key);
            uint32_t child[BVH_WIDTH] = {n.child[0], n.child[1], n.child[2], n.child[3]};
            if (ordered) {
                compareSwap(key, child, 0, 1);
                compareSwap(key, child, 2, 3);
                compareSwap(key, child, 0, 2);
                compareSwap(key, child, 1, 3);
                compareSwap(key, child, 1, 2);
            }
            // Farthest pushed first; enter the first hit child (the nearest, ordered).
            uint32_t next = BVH_NO_CHILD;
            float nextT = 0.0f;
            for (int i = BVH_WIDTH - 1; i >= 0; --i) {
                if (key[i] == kMissKey) continue;
                if (next != BVH_NO_CHILD) push(next, nextT);
                next = child[i];
                nextT = key[i];
            }
            ref = next != BVH_NO_CHILD ? next : pop();
        }
        if (ref == BVH_NO_CHILD) break;
        if (leaf(ref & ~BVH_LEAF_BIT)) return;
        ref = pop();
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
        [&](uint32_t first) {
            for (uint32_t i = first;; ++i) {
                const gpu::GpuTriangle& tri = triangles[i];
                TriangleHit h;
                // Strictly nearer only, as in the GLSL.
                if (intersectTriangle(shear, glm::vec3(tri.v0), glm::vec3(tri.v1),
                                      glm::vec3(tri.v2), tmin, best.t, h) &&
                    (h.t < best.t || best.triangle == NO_HIT))
                    best = {h.t, i, h.b1, h.b2};
                if (tri.v0.w != 0.0f) break;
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
        [&](uint32_t first) {
            for (uint32_t i = first;; ++i) {
                const gpu::GpuTriangle& tri = triangles[i];
                TriangleHit h;
                if (intersectTriangle(shear, glm::vec3(tri.v0), glm::vec3(tri.v1),
                                      glm::vec3(tri.v2), tmin, tmax, h))
                    return found = true;
                if (tri.v0.w != 0.0f) break;
            }
            return false;
        });
    return found;
}

}  // namespace pf
