// The CPU twin of the GLSL traversal against brute force: exact agreement (same
// arithmetic), ties only between triangles of bit-equal t; and watertightness of
// closed meshes through the whole BVH, box tests included.
#include <gtest/gtest.h>

#include "bvh/bvh_builder.h"
#include "bvh/bvh_traverse_reference.h"
#include "support/bvh/hit_compare.h"
#include "support/bvh/test_meshes.h"

namespace pf {
namespace {

using test::Positions;
using test::RayQuery;

struct Traced {
    std::vector<gpu::GpuTriangle> triangles;
    std::vector<gpu::GpuHit> closest;
    std::vector<uint32_t> any;
};

Traced traceAll(const Positions& p, const std::vector<RayQuery>& rays,
                const BvhBuildOptions& options = {}) {
    const Bvh bvh = buildBvh(p, options);
    Traced out;
    out.triangles = reorderTriangles(p, bvh);
    for (const RayQuery& r : rays) {
        out.closest.push_back(
            traverseClosest(bvh, out.triangles, r.origin, r.direction, r.tmin, r.tmax));
        out.any.push_back(
            traverseAny(bvh, out.triangles, r.origin, r.direction, r.tmin, r.tmax));
    }
    return out;
}

test::HitReport expectMatchesBruteForce(const Positions& p,
                                        const std::vector<RayQuery>& rays,
                                        const BvhBuildOptions& options = {}) {
    const Traced t = traceAll(p, rays, options);
    const test::HitReport report =
        test::compareHits(rays, t.closest, t.any, t.triangles, test::kExactHits);
    EXPECT_EQ(report.failures, 0u) << report.summary();
    return report;
}

TEST(BvhTraverse, MatchesBruteForceOnRandomSoup) {
    const Positions p = test::randomSoup(2000, 21);
    auto rays = test::randomRays(3000, 22, glm::vec3(-1.5f), glm::vec3(1.5f));
    // Short rays and rays starting late: tmin/tmax clip hits.
    for (const RayQuery& r :
         test::randomRays(1000, 23, glm::vec3(-1.0f), glm::vec3(1.0f), 0.2f, 0.6f))
        rays.push_back(r);
    const test::HitReport report = expectMatchesBruteForce(p, rays);
    EXPECT_GT(report.hits, 1000u);
    for (const BvhBuildOptions& o :
         {BvhBuildOptions{.maxLeafSize = 1}, BvhBuildOptions{.bins = 32}})
        expectMatchesBruteForce(p, rays, o);
}

TEST(BvhTraverse, MatchesBruteForceOnAdversarialMeshes) {
    struct Case {
        const char* name;
        Positions mesh;
        float extent;
    };
    const Case cases[] = {
        {"fan", test::vertexFan(64, 1.0f, glm::vec3(0.1f, -0.2f, 0.3f)), 1.5f},
        {"coplanar", test::coplanarOverlaps(300, 24), 1.0f},
        {"slivers", test::slivers(1000, 25), 1.5f},
        {"scale 1e4", test::transformed(test::randomSoup(1000, 26), 1e4f), 1.5e4f},
        {"scale 1e-3", test::transformed(test::randomSoup(1000, 27), 1e-3f), 1.5e-3f},
        {"far and small",
         test::transformed(test::randomSoup(1000, 28), 1.0f, glm::vec3(1e4f)), 1.5f},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        glm::vec3 center(0.0f);
        if (std::string(c.name) == "far and small") center = glm::vec3(1e4f);
        auto rays =
            test::raysAtFeatures(c.mesh, 2000, 29, center - c.extent, center + c.extent);
        for (const RayQuery& r :
             test::randomRays(1000, 30, center - c.extent, center + c.extent))
            rays.push_back(r);
        const test::HitReport report = expectMatchesBruteForce(c.mesh, rays);
        EXPECT_GT(report.hits, 100u) << report.summary();
    }
}

// Every ray from inside a closed mesh must hit it, also through shared edges and
// vertices, and also where boxes of the BVH meet.
void expectWatertight(const Positions& mesh, const std::vector<RayQuery>& rays) {
    for (const BvhBuildOptions& o :
         {BvhBuildOptions{}, BvhBuildOptions{.maxLeafSize = 1}}) {
        const Traced t = traceAll(mesh, rays, o);
        size_t misses = 0, anyMisses = 0;
        for (size_t i = 0; i < rays.size(); ++i) {
            misses += t.closest[i].triangle == NO_HIT;
            anyMisses += t.any[i] == 0;
        }
        EXPECT_EQ(misses, 0u);
        EXPECT_EQ(anyMisses, 0u);
        const test::HitReport report =
            test::compareHits(rays, t.closest, t.any, t.triangles, test::kExactHits);
        EXPECT_EQ(report.failures, 0u) << report.summary();
    }
}

TEST(BvhTraverse, ClosedSphereHasNoHolesFromInside) {
    for (float scale : {1.0f, 1e4f, 1e-3f}) {
        SCOPED_TRACE(::testing::Message() << "scale " << scale);
        const glm::vec3 center = scale * glm::vec3(0.2f, 0.1f, -0.3f);
        const Positions sphere = test::tessellatedSphere(24, 48, scale, center);
        expectWatertight(sphere,
                         test::raysFromInside(sphere, 4000, 31, center, 0.7f * scale));
    }
}

TEST(BvhTraverse, ClosedCubeHasNoHolesAlongExactLatticeDirections) {
    const Positions cube = test::tessellatedCube(4, 1.0f);
    // From the centre toward lattice points of the surface, directions with exact
    // zero components included: rays through vertices and edges of the tessellation,
    // along the planes where BVH boxes meet.
    std::vector<RayQuery> rays;
    const float steps[] = {-1.0f, -0.5f, -0.25f, 0.0f, 0.25f, 0.5f, 1.0f};
    for (float x : steps)
        for (float y : steps)
            for (float z : steps)
                if (x != 0.0f || y != 0.0f || z != 0.0f) {
                    rays.push_back({glm::vec3(0.0f), 0.0f, glm::vec3(x, y, z), 3.0e38f});
                    rays.push_back({glm::vec3(0.0f, 0.5f, -0.5f), 0.0f,
                                    glm::vec3(x, y, z), 3.0e38f});
                    rays.push_back({glm::vec3(0.5f, 0.0f, 0.25f), 0.1f,
                                    glm::vec3(x, y, z), 3.0e38f});
                }
    for (const RayQuery& r : test::raysFromInside(cube, 4000, 32, glm::vec3(0.0f), 0.9f))
        rays.push_back(r);
    expectWatertight(cube, rays);
}

// Rays along +x through the whole chain, starting at random distances.
std::vector<RayQuery> chainRays(size_t count, uint64_t seed) {
    test::TestRng rng(seed);
    std::vector<RayQuery> rays;
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3 o(-1.0f, rng.uniform(0.0f, 0.5f), rng.uniform(0.0f, 0.5f));
        rays.push_back(
            {o, std::ldexp(rng.uniform(), int(rng.next() % 100)), {1, 0, 0}, 3e38f});
    }
    return rays;
}

TEST(BvhTraverse, TreeAtTheDepthCapKeepsEveryStackEntry) {
    const Positions chain = test::deepChain(120);
    const BvhBuildOptions options{.bins = 2};
    ASSERT_EQ(buildBvh(chain, options).depth, BVH_MAX_DEPTH);
    const auto rays = chainRays(500, 33);
    const test::HitReport report = expectMatchesBruteForce(chain, rays, options);
    EXPECT_EQ(report.hits, rays.size());
}

TEST(BvhTraverse, EmptyBvhMissesEverything) {
    const Bvh bvh = buildBvh({});
    const gpu::GpuHit hit =
        traverseClosest(bvh, {}, glm::vec3(0), glm::vec3(1, 0, 0), 0, 1e30f);
    EXPECT_EQ(hit.triangle, NO_HIT);
    EXPECT_FALSE(traverseAny(bvh, {}, glm::vec3(0), glm::vec3(1, 0, 0), 0, 1e30f));
}

}  // namespace
}  // namespace pf
