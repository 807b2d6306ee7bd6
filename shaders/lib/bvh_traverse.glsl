// Closest-hit and any-hit queries against the scene BVH (built on the CPU by
// worker/bvh/bvh_builder.cpp, layout GpuBvhNode in shared/types.h).
//   in:  TRIANGLES (GpuTriangle, BVH leaf order), BVH_NODES (GpuBvhNode, root at 0),
//        declared here unless the including shader defines PF_BVH_BUFFERS_DECLARED
//        and declares `triangles[]` and `bvhNodes[]` itself
//   out: none; GpuHit.triangle is the index into triangles[] (leaf order)
// Stack-based, nearer child first for closest hit, return at the first hit for any
// hit. The stack holds BVH_STACK_SIZE entries; each level pushes at most one, and the
// builder caps the depth at BVH_MAX_DEPTH < BVH_STACK_SIZE, so it cannot overflow.
//
// Node boxes are tested by slabs with the padding of Ize, "Robust BVH Ray Traversal"
// (JCGT 2(2), 2013): the exit distance is scaled by 1 + 2*gamma so that rounding never
// culls a box the ray touches, which would undo the watertight triangle test. Our
// gamma is gamma(8), not the paper's gamma(3), because GLSL's 1/d may be off by 2.5
// ulp. Axes where the direction is 0 (or below FLT_MIN) are tested as "origin inside
// the slab" instead, so 0 * inf never makes a NaN.
//
// Limits: tmin >= 0; an empty BVH (no nodes bound) misses everything.
#ifndef PF_LIB_BVH_TRAVERSE_GLSL
#define PF_LIB_BVH_TRAVERSE_GLSL

#include "shared/types.h"
#include "shared/bindings.h"
#include "lib/ray_triangle.glsl"

// 1 + 10 ulp >= 1 + 2*gamma(8); the CPU twin is kSlabPadding in
// worker/bvh/bvh_traverse_reference.cpp.
#define BVH_SLAB_PADDING 1.0000012
#define BVH_FLT_MAX 3.402823466e38

#ifndef PF_BVH_BUFFERS_DECLARED
#define PF_BVH_BUFFERS_DECLARED
layout(std430, binding = BINDING_TRIANGLES) readonly buffer Triangles {
    GpuTriangle triangles[];
};
layout(std430, binding = BINDING_BVH_NODES) readonly buffer BvhNodes {
    GpuBvhNode bvhNodes[];
};
#endif

// Per-ray constants of the box test.
struct BvhRay {
    vec3 origin;
    vec3 invDir;     // 1 / direction; 1 on parallel axes
    bvec3 parallel;  // direction component 0: the ray never crosses those slabs
    bool anyParallel;
};

BvhRay makeBvhRay(vec3 origin, vec3 direction) {
    vec3 d = flushTinyDirection(direction);
    BvhRay r;
    r.origin = origin;
    r.parallel = equal(d, vec3(0.0));
    r.anyParallel = any(r.parallel);
    r.invDir = 1.0 / mix(d, vec3(1.0), r.parallel);
    return r;
}

// True when [tmin, tmax] of the ray overlaps the box; tEntry orders the children.
bool hitBox(BvhRay r, vec3 lo, vec3 hi, float tmin, float tmax, out float tEntry) {
    vec3 t0 = (lo - r.origin) * r.invDir;
    vec3 t1 = (hi - r.origin) * r.invDir;
    vec3 tNear = min(t0, t1);
    vec3 tFar = max(t0, t1);
    if (r.anyParallel) {
        // Here t0 = lo - o and t1 = hi - o: the slab holds the whole line when the
        // origin is inside it (boundary included), none of it otherwise.
        vec3 flatNear = mix(vec3(BVH_FLT_MAX), vec3(-BVH_FLT_MAX),
                            lessThanEqual(max(t0, -t1), vec3(0.0)));
        tNear = mix(tNear, flatNear, r.parallel);
        tFar = mix(tFar, -flatNear, r.parallel);
    }
    tEntry = max(max(tNear.x, tNear.y), max(tNear.z, tmin));
    float tExit = min(min(tFar.x, tFar.y), min(tFar.z, tmax)) * BVH_SLAB_PADDING;
    return tEntry <= tExit;
}

bool hitNode(BvhRay r, GpuBvhNode n, float tmin, float tmax, out float tEntry) {
    return hitBox(r, n.boundsMin.xyz, n.boundsMax.xyz, tmin, tmax, tEntry);
}

bool hitTriangle(RayShear r, uint i, float tmin, float tmax, out TriangleHit hit) {
    GpuTriangle tri = triangles[i];
    return intersectTriangle(r, tri.v0.xyz, tri.v1.xyz, tri.v2.xyz, tmin, tmax, hit);
}

uint bvhOffset(GpuBvhNode n) { return floatBitsToUint(n.boundsMin.w); }
uint bvhCount(GpuBvhNode n) { return floatBitsToUint(n.boundsMax.w); }

// Closest hit in [tmin, tmax]. On a miss hit.triangle = NO_HIT and hit.t = tmax.
// Ties (equal t at a shared edge or between coplanar triangles) may report either.
bool traceClosest(vec3 origin, vec3 direction, float tmin, float tmax, out GpuHit hit) {
    hit.t = tmax;
    hit.triangle = NO_HIT;
    hit.b1 = 0.0;
    hit.b2 = 0.0;
    if (bvhNodes.length() == 0) return false;
    BvhRay boxRay = makeBvhRay(origin, direction);
    RayShear shear = makeRayShear(origin, direction);
    GpuBvhNode node = bvhNodes[0];
    float tEntry;
    if (!hitNode(boxRay, node, tmin, tmax, tEntry)) return false;
    uint stack[BVH_STACK_SIZE];
    uint top = 0u;
    while (true) {
        uint offset = bvhOffset(node);
        uint count = bvhCount(node);
        if (count == 0u) {
            // Interior: go into the nearer child that the ray enters, keep the other.
            GpuBvhNode left = bvhNodes[offset];
            GpuBvhNode right = bvhNodes[offset + 1u];
            float tLeft, tRight;
            bool hitLeft = hitNode(boxRay, left, tmin, hit.t, tLeft);
            bool hitRight = hitNode(boxRay, right, tmin, hit.t, tRight);
            if (hitLeft && hitRight) {
                bool leftFirst = tLeft <= tRight;
                if (top < uint(BVH_STACK_SIZE))
                    stack[top++] = leftFirst ? offset + 1u : offset;
                node = leftFirst ? left : right;
                continue;
            }
            if (hitLeft || hitRight) {
                node = hitLeft ? left : right;
                continue;
            }
        } else {
            for (uint i = offset; i < offset + count; ++i) {
                TriangleHit th;
                // Strictly nearer only: the first triangle found at the final t stays,
                // and the reported t is that triangle's own t (not one clamped to hit.t).
                if (hitTriangle(shear, i, tmin, hit.t, th) &&
                    (th.t < hit.t || hit.triangle == NO_HIT)) {
                    hit.t = th.t;
                    hit.triangle = i;
                    hit.b1 = th.b1;
                    hit.b2 = th.b2;
                }
            }
        }
        if (top == 0u) break;
        node = bvhNodes[stack[--top]];
    }
    return hit.triangle != NO_HIT;
}

// True when anything lies in [tmin, tmax] (shadow rays); stops at the first hit.
bool traceAny(vec3 origin, vec3 direction, float tmin, float tmax) {
    if (bvhNodes.length() == 0) return false;
    BvhRay boxRay = makeBvhRay(origin, direction);
    RayShear shear = makeRayShear(origin, direction);
    GpuBvhNode node = bvhNodes[0];
    float tEntry;
    if (!hitNode(boxRay, node, tmin, tmax, tEntry)) return false;
    uint stack[BVH_STACK_SIZE];
    uint top = 0u;
    while (true) {
        uint offset = bvhOffset(node);
        uint count = bvhCount(node);
        if (count == 0u) {
            GpuBvhNode left = bvhNodes[offset];
            GpuBvhNode right = bvhNodes[offset + 1u];
            bool hitLeft = hitNode(boxRay, left, tmin, tmax, tEntry);
            bool hitRight = hitNode(boxRay, right, tmin, tmax, tEntry);
            if (hitLeft && hitRight && top < uint(BVH_STACK_SIZE))
                stack[top++] = offset + 1u;
            if (hitLeft || hitRight) {
                node = hitLeft ? left : right;
                continue;
            }
        } else {
            for (uint i = offset; i < offset + count; ++i) {
                TriangleHit th;
                if (hitTriangle(shear, i, tmin, tmax, th)) return true;
            }
        }
        if (top == 0u) break;
        node = bvhNodes[stack[--top]];
    }
    return false;
}

#endif
