#include "support/bvh/hit_compare.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "bvh/ray_triangle_reference.h"

namespace pf::test {
namespace {

constexpr size_t kMaxExamples = 8;

int64_t orderedBits(float f) {
    int32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    // Negative floats count down from -0 so that the integers are ordered like floats.
    return bits < 0 ? -int64_t(bits & 0x7fffffff) : int64_t(bits);
}

std::string describe(const RayQuery& r) {
    std::ostringstream s;
    s.precision(9);
    s << "origin (" << r.origin.x << ", " << r.origin.y << ", " << r.origin.z << ") dir ("
      << r.direction.x << ", " << r.direction.y << ", " << r.direction.z << ") t in ["
      << r.tmin << ", " << r.tmax << "]";
    return s.str();
}

std::string describe(const gpu::GpuHit& h) {
    std::ostringstream s;
    s.precision(9);
    if (h.triangle == NO_HIT) return "miss";
    s << "triangle " << h.triangle << " t " << h.t << " b (" << h.b1 << ", " << h.b2
      << ")";
    return s.str();
}

}  // namespace

uint32_t ulpDistance(float a, float b) {
    if (std::isnan(a) || std::isnan(b)) return UINT32_MAX;
    if (a == b) return 0;
    const int64_t d = orderedBits(a) - orderedBits(b);
    return static_cast<uint32_t>(std::min<int64_t>(d < 0 ? -d : d, UINT32_MAX));
}

std::string HitReport::summary() const {
    std::ostringstream s;
    s << rays << " rays, " << hits << " hits, " << ties << " ties, " << failures
      << " failures; max ulps: t " << maxTUlps << ", barycentric " << maxBaryUlps
      << ", tie " << maxTieUlps;
    for (const std::string& e : examples) s << "\n  " << e;
    return s.str();
}

HitReport compareHits(std::span<const RayQuery> rays,
                      std::span<const gpu::GpuHit> closest,
                      std::span<const uint32_t> anyHit,
                      std::span<const gpu::GpuTriangle> triangles,
                      HitTolerance tolerance) {
    HitReport report;
    report.rays = rays.size();
    for (size_t i = 0; i < rays.size(); ++i) {
        const RayQuery& r = rays[i];
        const gpu::GpuHit& got = closest[i];
        const gpu::GpuHit ref =
            bruteForceClosest(r.origin, r.direction, r.tmin, r.tmax, triangles);
        std::string problem;
        if (ref.triangle != NO_HIT) report.hits += 1;
        if (!anyHit.empty() && (anyHit[i] != 0) != (ref.triangle != NO_HIT))
            problem = anyHit[i] ? "any-hit says hit, reference misses"
                                : "any-hit says miss, reference hits";
        if ((got.triangle == NO_HIT) != (ref.triangle == NO_HIT)) {
            problem = "hit/miss disagrees";
        } else if (got.triangle == NO_HIT) {
            // Both missed.
        } else if (got.triangle >= triangles.size()) {
            problem = "triangle index out of range";
        } else {
            // The reported triangle's own reference hit (equal to `ref` when the same).
            const gpu::GpuTriangle& tri = triangles[got.triangle];
            TriangleHit own;
            const bool hitsOwn = intersectTriangle(
                makeRayShear(r.origin, r.direction), glm::vec3(tri.v0), glm::vec3(tri.v1),
                glm::vec3(tri.v2), r.tmin, r.tmax, own);
            if (!hitsOwn) {
                problem = "reported triangle is not hit by the reference test";
            } else {
                const uint32_t tUlps = ulpDistance(got.t, own.t);
                const uint32_t bUlps =
                    std::max(ulpDistance(got.b1, own.b1), ulpDistance(got.b2, own.b2));
                if (got.triangle == ref.triangle) {
                    report.maxTUlps = std::max(report.maxTUlps, tUlps);
                    report.maxBaryUlps = std::max(report.maxBaryUlps, bUlps);
                } else {
                    const uint32_t tieUlps = ulpDistance(own.t, ref.t);
                    report.maxTieUlps = std::max(report.maxTieUlps, tieUlps);
                    if (tieUlps > tolerance.tieUlps)
                        problem = "another triangle, farther than a tie (" +
                                  std::to_string(tieUlps) + " ulp)";
                    else
                        report.ties += 1;
                }
                if (problem.empty() && tUlps > tolerance.sameTriangleUlps)
                    problem = "t off by " + std::to_string(tUlps) + " ulp";
                if (problem.empty() && got.triangle == ref.triangle &&
                    bUlps > tolerance.sameTriangleUlps)
                    problem = "barycentrics off by " + std::to_string(bUlps) + " ulp";
            }
        }
        if (!problem.empty()) {
            report.failures += 1;
            if (report.examples.size() < kMaxExamples)
                report.examples.push_back("ray " + std::to_string(i) + ": " + problem +
                                          "; " + describe(r) + "; got " + describe(got) +
                                          "; reference " + describe(ref));
        }
    }
    return report;
}

}  // namespace pf::test
