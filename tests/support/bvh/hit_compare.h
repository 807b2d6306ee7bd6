// Compares closest/any hits from a BVH traversal (the CPU twin or the GPU) with
// bruteForceClosest() over the same leaf-order triangles, ray by ray.
//
// Why the rules are what they are: hit decisions use only +, -, * and comparisons,
// which CPU and GLSL round identically, so hit/miss, the set of triangles hit and the
// any-hit answer must agree exactly. Only t, b1, b2 are divided out, and GLSL may
// round a division within 2.5 ulp (the CPU within 0.5). Hence, per ray:
//  - hit vs miss must agree, and the any-hit flag must equal the reference's hit;
//  - same triangle as the reference: t, b1, b2 within `sameTriangleUlps`;
//  - another triangle (a tie): the reference must hit it too, its reference t must be
//    within `tieUlps` of the reference's closest t, and the reported t within
//    `sameTriangleUlps` of its reference t. Ties are real: a ray through a shared edge
//    or vertex hits every triangle there (watertight tests count boundaries), and
//    coplanar overlapping triangles are hit at the same t; a traversal in BVH order
//    may meet any of them first, and the reported t values of the candidates differ
//    only by the rounding of the division (GPU: |t_gpu - t_cpu| <= 3 ulp for each,
//    so the GPU's pick is within 6 ulp of the reference minimum).
// The CPU twin uses the reference's own arithmetic: both tolerances are 0 there.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "gl/gpu_types.h"
#include "support/bvh/test_meshes.h"

namespace pf::test {

struct HitTolerance {
    uint32_t sameTriangleUlps = 0;
    uint32_t tieUlps = 0;
};
inline constexpr HitTolerance kExactHits{0, 0};
inline constexpr HitTolerance kGpuHits{4, 8};

struct HitReport {
    size_t rays = 0;
    size_t hits = 0;                    // reference hits
    size_t ties = 0;                    // another triangle at an equal t, accepted
    size_t failures = 0;                // rays breaking a rule
    uint32_t maxTUlps = 0;              // largest t difference on the same triangle
    uint32_t maxBaryUlps = 0;           // largest b1/b2 difference on the same triangle
    uint32_t maxTieUlps = 0;            // largest reference-t gap of an accepted tie
    std::vector<std::string> examples;  // the first few failures, explained
    std::string summary() const;
};

// Distance in representable floats; 0 for +0 vs -0, UINT32_MAX when either is NaN.
uint32_t ulpDistance(float a, float b);

// `anyHit` may be empty (no any-hit answers to check).
HitReport compareHits(std::span<const RayQuery> rays,
                      std::span<const gpu::GpuHit> closest,
                      std::span<const uint32_t> anyHit,
                      std::span<const gpu::GpuTriangle> triangles,
                      HitTolerance tolerance);

}  // namespace pf::test
