// Compiled with -ffp-contract=off (worker/bvh/CMakeLists.txt): a fused multiply-add
// would round differently from the GLSL, whose intermediates are all `precise`.
#include "bvh/ray_triangle_reference.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace pf {
namespace {

// (x, y, z) -> (v[kx], v[ky], v[kz]) with kx = kz + 1, ky = kz + 2 (mod 3).
glm::vec3 permuteAxes(glm::vec3 v, int kz) {
    if (kz == 0) return {v.y, v.z, v.x};
    if (kz == 1) return {v.z, v.x, v.y};
    return v;
}

float flushTiny(float x) { return std::fabs(x) < FLT_MIN ? 0.0f : x; }

}  // namespace

RayShear makeRayShear(glm::vec3 origin, glm::vec3 direction) {
    const glm::vec3 d{flushTiny(direction.x), flushTiny(direction.y),
                      flushTiny(direction.z)};
    const glm::vec3 a = glm::abs(d);
    RayShear r;
    r.kz = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
    r.origin = permuteAxes(origin, r.kz);
    r.direction = permuteAxes(d, r.kz);
    return r;
}

bool intersectTriangle(const RayShear& ray, glm::vec3 v0, glm::vec3 v1, glm::vec3 v2,
                       float tmin, float tmax, TriangleHit& hit) {
    // Vertices relative to the origin, in the ray's permuted axes.
    const glm::vec3 a = permuteAxes(v0, ray.kz) - ray.origin;
    const glm::vec3 b = permuteAxes(v1, ray.kz) - ray.origin;
    const glm::vec3 c = permuteAxes(v2, ray.kz) - ray.origin;
    const float dx = ray.direction.x, dy = ray.direction.y, dz = ray.direction.z;

    // Shear so that the ray runs along +z (2-D plane scaled by dz).
    const float ax = a.x * dz - dx * a.z;
    const float ay = a.y * dz - dy * a.z;
    const float bx = b.x * dz - dx * b.z;
    const float by = b.y * dz - dy * b.z;
    const float cx = c.x * dz - dx * c.z;
    const float cy = c.y * dz - dy * c.z;

    // Edge functions; a zero may be a rounding artefact, so redo all three exactly
    // (products of floats are exact in double).
    float u = cx * by - cy * bx;
    float v = ax * cy - ay * cx;
    float w = bx * ay - by * ax;
    if (u == 0.0f || v == 0.0f || w == 0.0f) {
        u = float(double(cx) * double(by) - double(cy) * double(bx));
        v = float(double(ax) * double(cy) - double(ay) * double(cx));
        w = float(double(bx) * double(ay) - double(by) * double(ax));
    }
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f))
        return false;
    const float det = u + v + w;
    if (det == 0.0f) return false;

    // t = tNum / den, tested against [tmin, tmax] without dividing.
    float tNum = u * a.z + v * b.z + w * c.z;
    float den = det * dz;
    if (den < 0.0f) {
        tNum = -tNum;
        den = -den;
    }
    // The positive test, as in the GLSL, so that NaN misses.
    if (tNum >= tmin * den && tNum <= tmax * den) {
        hit.t = std::min(std::max(tNum / den, tmin), tmax);
        hit.b1 = v / det;
        hit.b2 = w / det;
        return true;
    }
    return false;
}

gpu::GpuHit bruteForceClosest(glm::vec3 origin, glm::vec3 direction, float tmin,
                              float tmax, std::span<const gpu::GpuTriangle> triangles) {
    const RayShear ray = makeRayShear(origin, direction);
    gpu::GpuHit best{tmax, NO_HIT, 0.0f, 0.0f};
    for (size_t i = 0; i < triangles.size(); ++i) {
        const gpu::GpuTriangle& tri = triangles[i];
        TriangleHit h;
        if (intersectTriangle(ray, glm::vec3(tri.v0), glm::vec3(tri.v1),
                              glm::vec3(tri.v2), tmin, best.t, h) &&
            (h.t < best.t || best.triangle == NO_HIT))
            best = {h.t, static_cast<uint32_t>(i), h.b1, h.b2};
    }
    return best;
}

bool bruteForceAny(glm::vec3 origin, glm::vec3 direction, float tmin, float tmax,
                   std::span<const gpu::GpuTriangle> triangles) {
    const RayShear ray = makeRayShear(origin, direction);
    for (const gpu::GpuTriangle& tri : triangles) {
        TriangleHit h;
        if (intersectTriangle(ray, glm::vec3(tri.v0), glm::vec3(tri.v1),
                              glm::vec3(tri.v2), tmin, tmax, h))
            return true;
    }
    return false;
}

}  // namespace pf
