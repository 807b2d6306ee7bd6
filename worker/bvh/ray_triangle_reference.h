// The CPU twin of shaders/lib/ray_triangle.glsl: the watertight ray/triangle test of
// Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection" (JCGT 2(1), 2013),
// float arithmetic with the double-precision fallback for edge functions that come
// out exactly zero, plus brute-force closest/any hit over a triangle array.
//
// The test is the same operation for operation as the GLSL (which marks every
// intermediate `precise`), so hit decisions agree bit for bit between CPU and GPU:
// they use only +, -, * and comparisons, which GLSL rounds exactly. Only the reported
// t, b1, b2 come from a division, which GLSL may round within 2.5 ulp.
//
// One deliberate change to the paper: its shear constants Sx = dx/dz, Sy = dy/dz,
// Sz = 1/dz are divisions, and a GPU whose division is not correctly rounded would
// then place every vertex differently from the CPU. We shear by multiplying through
// by dz instead (x' = x*dz - dx*z), which scales the 2-D plane by dz and the edge
// functions U, V, W by dz^2: the same per-vertex transform up to a uniform factor, so
// watertightness (shared edges see identical edge functions) and the double fallback
// are unchanged, and t = (U*Az + V*Bz + W*Cz) / (det * dz).
//
// No back-face culling. Limits: coordinates relative to the origin up to ~1e11 (T is
// cubic in them) and down to ~1e-12 (below that products go subnormal, which GPUs
// flush); direction components below FLT_MIN are flushed to zero on both sides.
#pragma once

#include <glm/glm.hpp>
#include <span>

#include "gl/gpu_types.h"

namespace pf {

// Per-ray constants of the test. The axes are permuted to (kx, ky, kz) with kz the
// direction's dominant axis, kx = kz + 1 and ky = kz + 2 (mod 3).
struct RayShear {
    int kz = 2;
    glm::vec3 origin{0.0f};     // origin in permuted axes
    glm::vec3 direction{0.0f};  // direction in permuted axes; direction.z dominant
};

RayShear makeRayShear(glm::vec3 origin, glm::vec3 direction);

struct TriangleHit {
    float t = 0.0f;   // ray parameter, clamped to [tmin, tmax]
    float b1 = 0.0f;  // barycentric weight of v1
    float b2 = 0.0f;  // barycentric weight of v2
};

// True when the ray meets the triangle (edges and vertices included) at t in
// [tmin, tmax]; degenerate (zero-area or edge-on) triangles are never hit.
bool intersectTriangle(const RayShear& ray, glm::vec3 v0, glm::vec3 v1, glm::vec3 v2,
                       float tmin, float tmax, TriangleHit& hit);

// Closest hit over all triangles in index order, by the GPU's rule: tmax narrows to
// each hit, and only a strictly nearer hit replaces the one held. So t is exactly the
// minimum of the single-triangle t values and the triangle the lowest index with that
// t (a BVH visits in another order: it may report another triangle of equal t).
// triangle == NO_HIT (t = tmax) on a miss.
gpu::GpuHit bruteForceClosest(glm::vec3 origin, glm::vec3 direction, float tmin,
                              float tmax, std::span<const gpu::GpuTriangle> triangles);
bool bruteForceAny(glm::vec3 origin, glm::vec3 direction, float tmin, float tmax,
                   std::span<const gpu::GpuTriangle> triangles);

}  // namespace pf
