#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bvh/ray_triangle_reference.h"
#include "support/bvh/test_meshes.h"

namespace pf {
namespace {

bool hit(glm::vec3 o, glm::vec3 d, glm::vec3 a, glm::vec3 b, glm::vec3 c, float tmin,
         float tmax, TriangleHit* out = nullptr) {
    TriangleHit h;
    const bool r = intersectTriangle(makeRayShear(o, d), a, b, c, tmin, tmax, h);
    if (out) *out = h;
    return r;
}

const glm::vec3 kA(0, 0, 0), kB(1, 0, 0), kC(0, 1, 0);

TEST(BvhRayTriangle, InteriorHitHasTAndBarycentrics) {
    TriangleHit h;
    ASSERT_TRUE(hit({0.25f, 0.5f, 2.0f}, {0, 0, -1}, kA, kB, kC, 0, 10, &h));
    EXPECT_FLOAT_EQ(h.t, 2.0f);
    EXPECT_FLOAT_EQ(h.b1, 0.25f);
    EXPECT_FLOAT_EQ(h.b2, 0.5f);
    // Unnormalised direction: t in units of its length.
    ASSERT_TRUE(hit({0.25f, 0.5f, 2.0f}, {0, 0, -4}, kA, kB, kC, 0, 10, &h));
    EXPECT_FLOAT_EQ(h.t, 0.5f);
}

TEST(BvhRayTriangle, BothWindingsHitAtTheSameT) {
    TriangleHit front, back;
    ASSERT_TRUE(hit({0.2f, 0.3f, 1.0f}, {0.1f, 0.05f, -1}, kA, kB, kC, 0, 10, &front));
    ASSERT_TRUE(hit({0.2f, 0.3f, 1.0f}, {0.1f, 0.05f, -1}, kA, kC, kB, 0, 10, &back));
    EXPECT_EQ(front.t, back.t);
    EXPECT_EQ(front.b1, back.b2);
}

TEST(BvhRayTriangle, EdgesAndVerticesCount) {
    EXPECT_TRUE(hit({0.5f, 0, 1}, {0, 0, -1}, kA, kB, kC, 0, 10));     // edge AB
    EXPECT_TRUE(hit({0.5f, 0.5f, 1}, {0, 0, -1}, kA, kB, kC, 0, 10));  // edge BC
    EXPECT_TRUE(hit({0, 0, 1}, {0, 0, -1}, kA, kB, kC, 0, 10));        // vertex A
    EXPECT_TRUE(hit({1, 0, 1}, {0, 0, -1}, kA, kB, kC, 0, 10));        // vertex B
    EXPECT_FALSE(hit({0.5f, -1e-7f, 1}, {0, 0, -1}, kA, kB, kC, 0, 10));
}

TEST(BvhRayTriangle, RespectsTheInterval) {
    // Hit at t = 2: inclusive at both ends.
    EXPECT_TRUE(hit({0.2f, 0.2f, 2}, {0, 0, -1}, kA, kB, kC, 0, 2));
    EXPECT_TRUE(hit({0.2f, 0.2f, 2}, {0, 0, -1}, kA, kB, kC, 2, 3));
    EXPECT_FALSE(hit({0.2f, 0.2f, 2}, {0, 0, -1}, kA, kB, kC, 0, 1.999f));
    EXPECT_FALSE(hit({0.2f, 0.2f, 2}, {0, 0, -1}, kA, kB, kC, 2.001f, 3));
    EXPECT_FALSE(hit({0.2f, 0.2f, 2}, {0, 0, 1}, kA, kB, kC, 0, 10));  // behind
}

TEST(BvhRayTriangle, DegenerateAndEdgeOnTrianglesMiss) {
    const glm::vec3 p(0.3f, 0.3f, 0);
    EXPECT_FALSE(hit({0.3f, 0.3f, 1}, {0, 0, -1}, p, p, p, 0, 10));         // a point
    EXPECT_FALSE(hit({0.5f, 0, 1}, {0, 0, -1}, kA, kB, 0.5f * kB, 0, 10));  // a segment
    EXPECT_FALSE(hit({-1, 0.2f, 0}, {1, 0, 0}, kA, kB, kC, 0, 10));  // in its plane
    EXPECT_FALSE(hit({0, 0, 0}, {0, 0, 0}, kA, kB, kC, 0, 10));      // no direction
}

TEST(BvhRayTriangle, NonFiniteVerticesAndRaysMiss) {
    const float nan = std::nanf(""), inf = std::numeric_limits<float>::infinity();
    EXPECT_FALSE(hit({0.2f, 0.2f, 1}, {0, 0, -1}, {nan, 0, 0}, kB, kC, 0, 10));
    EXPECT_FALSE(hit({0.2f, 0.2f, 1}, {0, 0, -1}, {inf, 0, 0}, kB, kC, 0, 10));
    EXPECT_FALSE(hit({0.2f, 0.2f, 1}, {0, nan, -1}, kA, kB, kC, 0, 10));
    EXPECT_FALSE(hit({nan, 0.2f, 1}, {0, 0, -1}, kA, kB, kC, 0, 10));
}

TEST(BvhRayTriangle, SharedEdgeOfAQuadNeverLetsARayThrough) {
    // A planar quad split along its diagonal, at awkward coordinates. Rays from all
    // sides aimed at points of the diagonal (which land within rounding of it, inside
    // the quad) must hit one of the halves: the watertight case.
    const glm::vec3 p0(0.1f, 0.2f, 0.0f), p1(1.3f, 0.1f, 0.0f), p2(1.1f, 1.7f, 0.0f),
        p3(0.3f, 1.2f, 0.0f);
    test::TestRng rng(41);
    size_t leaks = 0;
    for (int i = 0; i < 200000; ++i) {
        const glm::vec3 target = glm::mix(p0, p2, rng.uniform(0.01f, 0.99f));
        const glm::vec3 origin = target + rng.uniform(0.1f, 10.0f) * rng.unitVector();
        const glm::vec3 d = target - origin;
        leaks += !hit(origin, d, p0, p1, p2, 0, 10) && !hit(origin, d, p0, p2, p3, 0, 10);
    }
    EXPECT_EQ(leaks, 0u);
}

TEST(BvhRayTriangle, BruteForceReportsTheLowestIndexOfEqualT) {
    // The same triangle twice, and a farther one first.
    std::vector<gpu::GpuTriangle> tris = {
        {glm::vec4(kA - glm::vec3(0, 0, 1), 0), glm::vec4(kB - glm::vec3(0, 0, 1), 0),
         glm::vec4(kC - glm::vec3(0, 0, 1), 0)},
        {glm::vec4(kA, 0), glm::vec4(kB, 0), glm::vec4(kC, 0)},
        {glm::vec4(kA, 0), glm::vec4(kB, 0), glm::vec4(kC, 0)},
    };
    const gpu::GpuHit h = bruteForceClosest({0.2f, 0.2f, 1}, {0, 0, -1}, 0, 10, tris);
    EXPECT_EQ(h.triangle, 1u);
    EXPECT_EQ(h.t, 1.0f);
    EXPECT_TRUE(bruteForceAny({0.2f, 0.2f, 1}, {0, 0, -1}, 0, 10, tris));
    EXPECT_FALSE(bruteForceAny({0.2f, 0.2f, 1}, {0, 0, -1}, 0, 0.5f, tris));
    const gpu::GpuHit miss = bruteForceClosest({5, 5, 1}, {0, 0, -1}, 0, 10, tris);
    EXPECT_EQ(miss.triangle, NO_HIT);
    EXPECT_EQ(miss.t, 10.0f);
}

}  // namespace
}  // namespace pf
