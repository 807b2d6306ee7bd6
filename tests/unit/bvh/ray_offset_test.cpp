#include "bvh/ray_offset.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bvh/ray_triangle_reference.h"
#include "support/bvh/test_meshes.h"

namespace pf {
namespace {

double signedDistance(glm::vec3 q, glm::vec3 p, glm::vec3 n) {
    return glm::dot(glm::dvec3(q) - glm::dvec3(p), glm::dvec3(n));
}

TEST(BvhRayOffset, MovesOntoTheNormalSideAtEveryScale) {
    test::TestRng rng(51);
    for (float scale : {1e-3f, 1.0f, 1e4f, 1e-6f, 1e7f}) {
        SCOPED_TRACE(::testing::Message() << "scale " << scale);
        size_t wrongSide = 0, tooFar = 0;
        for (int i = 0; i < 20000; ++i) {
            const glm::vec3 n = rng.unitVector();
            // Near 0 (the fixed-offset branch), around the scene and at its edge.
            const float radius =
                scale * (i % 3 == 0 ? 1e-3f : (i % 3 == 1 ? 0.5f : 1.0f));
            const glm::vec3 p = radius * rng.uniform() * rng.unitVector();
            const glm::vec3 q = offsetRayOrigin(p, n, scale);
            const double d = signedDistance(q, p, n);
            wrongSide += !(d > 0.0);
            // Small against the scene: at most ~3e-5 of the radius.
            tooFar += glm::length(glm::dvec3(q) - glm::dvec3(p)) > 1e-4 * scale;
        }
        EXPECT_EQ(wrongSide, 0u);
        EXPECT_EQ(tooFar, 0u);
    }
}

TEST(BvhRayOffset, IsExactlyScaleInvariantForPowersOfTwo) {
    // Scaling p and the scene by 2^k scales ulps and both constants by 2^k exactly.
    test::TestRng rng(52);
    for (float s : {0x1.0p-10f, 0x1.0p13f, 0x1.0p20f}) {
        for (int i = 0; i < 5000; ++i) {
            const glm::vec3 n = rng.unitVector();
            const glm::vec3 p = (i % 2 ? 0.01f : 1.0f) * rng.uniform() * rng.unitVector();
            EXPECT_EQ(offsetRayOrigin(s * p, n, s * 1.0f),
                      s * offsetRayOrigin(p, n, 1.0f));
        }
    }
}

TEST(BvhRayOffset, BadSceneScaleCountsAsOne) {
    const glm::vec3 p(0.001f, 2.0f, -3.0f), n(0.0f, 0.6f, 0.8f);
    EXPECT_EQ(offsetRayOrigin(p, n, 0.0f), offsetRayOrigin(p, n, 1.0f));
    EXPECT_EQ(offsetRayOrigin(p, n, std::nanf("")), offsetRayOrigin(p, n, 1.0f));
}

// A point sampled on a triangle (off its plane by rounding), offset, must not see the
// triangle again: not leaving on the normal side, nor on the other side with -n.
TEST(BvhRayOffset, NextRayNeverHitsTheSurfaceItLeaves) {
    test::TestRng rng(53);
    struct Case {
        float size;
        glm::vec3 where;
    };
    // Triangles at the origin, off it, and at the survey coordinates of issue 20 (a
    // scene not re-centred, where only the ulp branch is left).
    const Case cases[] = {{1.0f, glm::vec3(0)},
                          {1e-3f, glm::vec3(0)},
                          {1e4f, glm::vec3(0)},
                          {1e-2f, glm::vec3(3, -2, 1)},
                          {1e-3f, glm::vec3(9e3f, 1e3f, -5e3f)},
                          {1.0f, glm::vec3(1e5f, 5e4f, -1e5f)},
                          {1.0f, glm::vec3(1e7f, 5e6f, -1e7f)}};
    for (const Case& c : cases) {
        SCOPED_TRACE(::testing::Message() << "size " << c.size << " at " << c.where.x);
        size_t selfHits = 0;
        for (int i = 0; i < 20000; ++i) {
            const glm::vec3 a = c.where + c.size * rng.inBox(glm::vec3(-1), glm::vec3(1));
            const glm::vec3 b = c.where + c.size * rng.inBox(glm::vec3(-1), glm::vec3(1));
            const glm::vec3 e = c.where + c.size * rng.inBox(glm::vec3(-1), glm::vec3(1));
            const glm::vec3 cr = glm::cross(b - a, e - a);
            if (!(glm::length(cr) > 1e-3f * c.size * c.size)) continue;
            const glm::vec3 n = glm::normalize(cr);
            float u = rng.uniform(), v = rng.uniform();
            if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
            const glm::vec3 p = (1.0f - u - v) * a + u * b + v * e;
            const float side = (i % 2) ? 1.0f : -1.0f;  // reflection or transmission
            const glm::vec3 origin = offsetRayOrigin(p, side * n, rayOffsetScale(a, b, e));
            glm::vec3 d = rng.unitVector();
            if (glm::dot(d, side * n) < 0.0f) d = -d;
            TriangleHit h;
            selfHits +=
                intersectTriangle(makeRayShear(origin, d), a, b, e, 0.0f, 3e38f, h);
        }
        EXPECT_EQ(selfHits, 0u);
    }
}

// Issue 20: two rooms 1e5 apart, re-centred at the camera in one. Scaled by the scene's
// bounding radius (5e4), the fixed offset near the origin was 0.76 units, a third of
// the room; scaled by the triangle's own coordinates it stays as small as in a room
// alone, wherever the rest of the scene lies.
TEST(BvhRayOffset, StaysSmallNearTheOriginWhereverTheRestOfTheSceneLies) {
    test::TestRng rng(54);
    size_t tooFar = 0;
    for (int i = 0; i < 20000; ++i) {
        // A wall of a 2-unit room in front of the camera at the origin.
        const glm::vec3 a(-1, -1, -3), b(1, -1, -3), e(1, 1, -3);
        float u = rng.uniform(), v = rng.uniform();
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
        const glm::vec3 p = (1.0f - u - v) * a + u * b + v * e;
        const glm::vec3 q = offsetRayOrigin(p, rng.unitVector(), rayOffsetScale(a, b, e));
        tooFar += glm::length(glm::dvec3(q) - glm::dvec3(p)) > 1e-4;  // 1/20000 of the room
    }
    EXPECT_EQ(tooFar, 0u);
}

TEST(BvhRayOffset, ScaleIsTheTrianglesLargestCoordinate) {
    EXPECT_EQ(rayOffsetScale({0.5f, -2.0f, 0.0f}, {1.0f, 1.0f, 1.0f}, {0.0f, 0.0f, -3.5f}), 3.5f);
    EXPECT_EQ(rayOffsetScale({1e5f, 5e4f, -1e5f}, {1e5f, 5e4f, -1e5f - 2.0f}, {1e5f, 5e4f, -1e5f}), 1e5f + 2.0f);
}

}  // namespace
}  // namespace pf
