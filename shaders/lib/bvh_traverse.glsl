// Closest-hit and any-hit queries against the scene's 4-wide BVH (GpuWideBvhNode in
// shared/types.h, collapsed from the binned-SAH binary BVH by worker/bvh/bvh_wide.cpp).
//   in:  TRIANGLES (GpuTriangle, BVH leaf order, v0.w = 1 ends a leaf), BVH_NODES
//        (GpuWideBvhNode, root at 0), read through lib/scene_buffers.glsl (a storage
//        block each, or a buffer texture where one block is too small)
//   out: none; GpuHit.triangle is the index into the triangles (leaf order)
// The CPU twin, step for step, is worker/bvh/bvh_traverse_reference.cpp; tests check the
// two agree bit for bit (tests/gpu/bvh) where division is correctly rounded, as on
// llvmpipe (elsewhere t may differ in its last bits, GLSL allowing 2.5 ulp).
//
// Traversal: one 64-byte node fetch tests all four child boxes (8-bit planes decoded
// into vec4s, then 24 vec4 slab operations); the root is read at a constant index, so a
// SIMD batch or warp fetches it once. Closest hit sorts the hit children near to far
// with a five-comparator network of selects (no branches), pushes all but the nearest
// onto the stack with their entry distances, and enters the nearest; an entry popped
// whose entry distance lies beyond the closest hit so far is skipped without a fetch.
// Any hit skips the sort and returns at the first hit. Leaves go on the same stack as
// nodes (BVH_LEAF_BIT | first triangle), and the loop is the "while-while" of Aila and
// Laine ("Understanding the Efficiency of Ray Traversal on GPUs", HPG 2009): descend
// through nodes until the ray holds a leaf, then test its triangles, so rays of one SIMD
// batch (llvmpipe's lanes, a warp) do node steps and triangle steps together instead of
// one ray's leaf stalling the others' nodes. The stack is a plain array of
// BVH_STACK_SIZE entries (local memory on NVIDIA); the collapse bounds what a ray can
// push (bvh_wide.h), so it cannot overflow. Not done: 8-wide nodes (Ylitie et al.'s
// 80-byte node; more child tests a step, a harder collapse) and a short stack with
// restarts; a four-entry register stack in front of the array was no faster on
// llvmpipe.
//
// Node boxes are tested by slabs with the padding of Ize, "Robust BVH Ray Traversal"
// (JCGT 2(2), 2013): the exit distance is scaled by 1 + 2*gamma so that rounding never
// culls a box the ray touches, which would undo the watertight triangle test. Our
// gamma is gamma(8), not the paper's gamma(3), because GLSL's 1/d may be off by 2.5
// ulp. Axes where the direction is 0 (or below FLT_MIN) are tested as "origin inside
// the slab" instead, so 0 * inf never makes a NaN. The test against a popped entry
// (entry <= tmax * padding) is the same test the box passed, with today's tmax.
//
// Limits: tmin >= 0, tmax finite; an empty BVH (no nodes bound) misses everything.
#ifndef PF_LIB_BVH_TRAVERSE_GLSL
#define PF_LIB_BVH_TRAVERSE_GLSL

#include "shared/types.h"
#include "shared/bindings.h"
#include "lib/ray_triangle.glsl"
#include "lib/scene_buffers.glsl"

// 1 + 10 ulp >= 1 + 2*gamma(8); the CPU twin is kSlabPadding in
// worker/bvh/bvh_traverse_reference.cpp.
#define BVH_SLAB_PADDING 1.0000012
#define BVH_FLT_MAX 3.402823466e38
// The sort key of a child the ray misses.
#define BVH_MISS_KEY uintBitsToFloat(0x7f800000u)

// A hit the traversal keeps: every one, unless the shader defined a filter before
// including this file (lib/alpha_mask.glsl: glTF alphaMode cut-outs).
#ifndef BVH_HIT_FILTER
#define BVH_HIT_FILTER(i, th) true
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

// Near and far distance of one axis's four slabs; on a parallel axis (t0 = lo - o,
// t1 = hi - o there) the whole line when the origin is inside the slab, else nothing.
void slabs(vec4 t0, vec4 t1, bool parallel, out vec4 tNear, out vec4 tFar) {
    tNear = min(t0, t1);
    tFar = max(t0, t1);
    if (parallel) {
        tNear = mix(vec4(BVH_FLT_MAX), vec4(-BVH_FLT_MAX),
                    lessThanEqual(max(t0, -t1), vec4(0.0)));
        tFar = -tNear;
    }
}

// The four planes of one axis side, decoded: origin + q * 2^e (types.h, GpuWideBvhNode).
// q * 2^e is exact, so this is one rounding whether or not it is fused, as on the CPU.
vec4 bvhPlanes(uint q, float origin, float scale) {
    precise vec4 p = origin + vec4((uvec4(q) >> uvec4(0u, 8u, 16u, 24u)) & uvec4(0xffu)) * scale;
    return p;
}

// Entry distance of each child box the ray's [tmin, tmax] overlaps, BVH_MISS_KEY for
// the others and for empty slots.
vec4 hitChildren(BvhRay r, uint node, float tmin, float tmax, out uvec4 child) {
    GpuWideBvhNode n = bvhNodeAt(node);
    vec4 o = n.origin;
    uvec4 qxy = n.qxy;
    uvec2 qz = n.qz.xy;
    child = n.child;
    uint e = floatBitsToUint(o.w);
    vec3 scale = uintBitsToFloat(((uvec3(e) >> uvec3(0u, 8u, 16u)) & uvec3(0xffu)) << 23u);
    vec4 nx, fx, ny, fy, nz, fz;
    slabs((bvhPlanes(qxy.x, o.x, scale.x) - r.origin.x) * r.invDir.x,
          (bvhPlanes(qxy.y, o.x, scale.x) - r.origin.x) * r.invDir.x, r.parallel.x, nx, fx);
    slabs((bvhPlanes(qxy.z, o.y, scale.y) - r.origin.y) * r.invDir.y,
          (bvhPlanes(qxy.w, o.y, scale.y) - r.origin.y) * r.invDir.y, r.parallel.y, ny, fy);
    slabs((bvhPlanes(qz.x, o.z, scale.z) - r.origin.z) * r.invDir.z,
          (bvhPlanes(qz.y, o.z, scale.z) - r.origin.z) * r.invDir.z, r.parallel.z, nz, fz);
    vec4 tEntry = max(max(nx, ny), max(nz, vec4(tmin)));
    vec4 tExit = min(min(fx, fy), min(fz, vec4(tmax))) * BVH_SLAB_PADDING;
    bvec4 hit = lessThanEqual(tEntry, tExit);
    bvec4 present = notEqual(child, uvec4(BVH_NO_CHILD));
    return mix(vec4(BVH_MISS_KEY), tEntry, bvec4(uvec4(hit) & uvec4(present)));
}

// One comparator of the sorting network: (key, child) at a and b in ascending order.
#define BVH_ORDER(a, b)                                  \
    {                                                    \
        bool swap = key.b < key.a;                       \
        float ka = key.a;                                \
        uint ca = child.a;                               \
        key.a = swap ? key.b : ka;                       \
        key.b = swap ? ka : key.b;                       \
        child.a = swap ? child.b : ca;                   \
        child.b = swap ? ca : child.b;                   \
    }

// Closest hit in [tmin, tmax]. On a miss hit.triangle = NO_HIT and hit.t = tmax.
// Ties (equal t at a shared edge or between coplanar triangles) report the first
// triangle met in the traversal order, which the CPU twin shares.
// One node step of traceClosest: sort the hit children of `node` near to far, push
// all but the nearest, and set `ref` to the nearest (or to what the stack gives).
#define BVH_CLOSEST_STEP(node)                                                         \
    {                                                                                  \
        uvec4 child;                                                                   \
        vec4 key = hitChildren(boxRay, node, tmin, hit.t, child);                      \
        BVH_ORDER(x, y)                                                                \
        BVH_ORDER(z, w)                                                                \
        BVH_ORDER(x, z)                                                                \
        BVH_ORDER(y, w)                                                                \
        BVH_ORDER(y, z)                                                                \
        /* Hit children are now a prefix, nearest first: push the others far to near. */ \
        if (key.w != BVH_MISS_KEY) {                                                   \
            stackRef[top] = child.w;                                                   \
            stackT[top++] = key.w;                                                     \
        }                                                                              \
        if (key.z != BVH_MISS_KEY) {                                                   \
            stackRef[top] = child.z;                                                   \
            stackT[top++] = key.z;                                                     \
        }                                                                              \
        if (key.y != BVH_MISS_KEY) {                                                   \
            stackRef[top] = child.y;                                                   \
            stackT[top++] = key.y;                                                     \
        }                                                                              \
        ref = key.x != BVH_MISS_KEY ? child.x : BVH_NO_CHILD;                          \
        if (ref == BVH_NO_CHILD) BVH_POP_CLOSEST                                       \
    }

// ref = the newest stack entry whose entry distance still lies within the closest hit
// (the test its box passed, with today's tmax); BVH_NO_CHILD when none is left.
#define BVH_POP_CLOSEST                                                                \
    {                                                                                  \
        ref = BVH_NO_CHILD;                                                            \
        while (top > 0u) {                                                             \
            --top;                                                                     \
            if (stackT[top] <= hit.t * BVH_SLAB_PADDING) {                             \
                ref = stackRef[top];                                                   \
                break;                                                                 \
            }                                                                          \
        }                                                                              \
    }

// Closest hit in [tmin, tmax]. On a miss hit.triangle = NO_HIT and hit.t = tmax.
// Ties (equal t at a shared edge or between coplanar triangles) report the first
// triangle met in the traversal order, which the CPU twin shares.
bool traceClosest(vec3 origin, vec3 direction, float tmin, float tmax, out GpuHit hit) {
    hit.t = tmax;
    hit.triangle = NO_HIT;
    hit.b1 = 0.0;
    hit.b2 = 0.0;
    if (bvhEmpty()) return false;
    BvhRay boxRay = makeBvhRay(origin, direction);
    RayShear shear = makeRayShear(origin, direction);
    uint stackRef[BVH_STACK_SIZE];
    float stackT[BVH_STACK_SIZE];
    uint top = 0u;
    uint ref;
    // The root at a constant index: every ray reads it, and a uniform address is one
    // fetch for the whole SIMD batch or warp instead of one a lane.
    BVH_CLOSEST_STEP(0u)
    while (ref != BVH_NO_CHILD) {
        // Nodes until this ray holds a leaf (or nothing is left).
        while (ref < BVH_LEAF_BIT) BVH_CLOSEST_STEP(ref)
        if (ref == BVH_NO_CHILD) break;
        // A leaf: its triangles run to the one marked last (v0.w = 1).
        for (uint i = ref & ~BVH_LEAF_BIT;; ++i) {
            GpuTriangle tri = triangleAt(i);
            TriangleHit th;
            // Strictly nearer only: the first triangle found at the final t stays,
            // and the reported t is that triangle's own t (not one clamped to hit.t).
            if (intersectTriangle(shear, tri.v0.xyz, tri.v1.xyz, tri.v2.xyz, tmin, hit.t,
                                  th) &&
                (th.t < hit.t || hit.triangle == NO_HIT) && BVH_HIT_FILTER(i, th)) {
                hit.t = th.t;
                hit.triangle = i;
                hit.b1 = th.b1;
                hit.b2 = th.b2;
            }
            if (tri.v0.w != 0.0) break;
        }
        BVH_POP_CLOSEST
    }
    return hit.triangle != NO_HIT;
}

// One node step of traceAny: push the hit children of `node` but the first, in slot
// order, and set `ref` to the first (or to the top of the stack).
#define BVH_ANY_STEP(node)                                                             \
    {                                                                                  \
        uvec4 child;                                                                   \
        vec4 key = hitChildren(boxRay, node, tmin, tmax, child);                       \
        ref = BVH_NO_CHILD;                                                            \
        if (key.w != BVH_MISS_KEY) ref = child.w;                                      \
        if (key.z != BVH_MISS_KEY) {                                                   \
            if (ref != BVH_NO_CHILD) stackRef[top++] = ref;                            \
            ref = child.z;                                                             \
        }                                                                              \
        if (key.y != BVH_MISS_KEY) {                                                   \
            if (ref != BVH_NO_CHILD) stackRef[top++] = ref;                            \
            ref = child.y;                                                             \
        }                                                                              \
        if (key.x != BVH_MISS_KEY) {                                                   \
            if (ref != BVH_NO_CHILD) stackRef[top++] = ref;                            \
            ref = child.x;                                                             \
        }                                                                              \
        if (ref == BVH_NO_CHILD && top > 0u) ref = stackRef[--top];                    \
    }

// True when anything lies in [tmin, tmax] (shadow rays); stops at the first hit.
// Children in slot order, no sort and no entry distances: nothing narrows tmax, so
// every entry pushed stays worth visiting.
bool traceAny(vec3 origin, vec3 direction, float tmin, float tmax) {
    if (bvhEmpty()) return false;
    BvhRay boxRay = makeBvhRay(origin, direction);
    RayShear shear = makeRayShear(origin, direction);
    uint stackRef[BVH_STACK_SIZE];
    uint top = 0u;
    uint ref;
    BVH_ANY_STEP(0u)  // the root at a constant index, as in traceClosest
    while (ref != BVH_NO_CHILD) {
        while (ref < BVH_LEAF_BIT) BVH_ANY_STEP(ref)
        if (ref == BVH_NO_CHILD) break;
        for (uint i = ref & ~BVH_LEAF_BIT;; ++i) {
            GpuTriangle tri = triangleAt(i);
            TriangleHit th;
            if (intersectTriangle(shear, tri.v0.xyz, tri.v1.xyz, tri.v2.xyz, tmin, tmax, th) &&
                BVH_HIT_FILTER(i, th))
                return true;
            if (tri.v0.w != 0.0) break;
        }
        ref = top > 0u ? stackRef[--top] : BVH_NO_CHILD;
    }
    return false;
}

#endif
