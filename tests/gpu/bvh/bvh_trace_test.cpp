// GPU traceClosest/traceAny (shaders/lib/bvh_traverse.glsl through the test shader
// shaders/tests/bvh_query.comp) against the CPU brute force, ray by ray. The rules and
// tolerances (hit/miss exact, t within 4 ulp, ties within 8 ulp) are explained in
// tests/support/bvh/hit_compare.h. And against the CPU twin of the traversal
// (bvh_traverse_reference.h), which walks the same wide BVH in the same order: there
// the answers must be identical, same triangle, same t, b1, b2 bits and the same
// any-hit answer. That holds where the GPU's division is correctly rounded, as on
// llvmpipe; GLSL allows 2.5 ulp there, and a GPU that uses it may differ in the last
// bits of t (and so, at a tie, in the triangle). Counts stay small for llvmpipe.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "bvh/bvh_builder.h"
#include "bvh/bvh_traverse_reference.h"
#include "bvh/ray_offset.h"
#include "gl/buffer.h"
#include "gl/buffer_texture.h"
#include "gl/compute_program.h"
#include "gl/dispatch.h"
#include "support/gpu_context.h"
#include "support/bvh/gpu_bvh.h"
#include "support/bvh/hit_compare.h"
#include "support/bvh/test_meshes.h"
#include "support/bvh/test_trees.h"

namespace pf {
namespace {

using test::Positions;
using test::RayQuery;

// BvhQueryResult of bvh_query.comp.
struct QueryResult {
    gpu::GpuHit closest;
    uint32_t anyHit, pad0, pad1, pad2;
};
static_assert(sizeof(QueryResult) == 32);

struct GpuTrace {
    std::vector<gpu::GpuTriangle> triangles;  // leaf order
    std::vector<gpu::GpuHit> closest;
    std::vector<uint32_t> any;
    int depth = 0;
    double seconds = 0;
    // The CPU twin on the same BVH and rays.
    std::vector<gpu::GpuHit> cpuClosest;
    std::vector<uint32_t> cpuAny;
};

GpuTrace traceOnGpu(const Bvh& bvh, const Positions& mesh, const std::vector<RayQuery>& rays) {
    test::gpuContext();
    GpuTrace out;
    out.depth = bvh.depth;
    const test::BoundBvh bound(mesh, bvh);
    out.triangles = bound.triangles;
    gl::Buffer queries = gl::Buffer::of(rays);
    gl::Buffer results(rays.size() * sizeof(QueryResult));
    queries.bindStorage(BINDING_TEST_IN);
    results.bindStorage(BINDING_TEST_OUT);
    static gl::ComputeProgram program = [] {
        // llvmpipe compiles on first dispatch; do that outside the timed run.
        gl::ComputeProgram p("tests/bvh_query.comp");
        p.set("u_count", 1u);
        gl::dispatch("test: bvh query warm-up", p, 1);
        gl::finish();
        return p;
    }();
    program.set("u_count", static_cast<GLuint>(rays.size()));
    const auto start = std::chrono::steady_clock::now();
    gl::dispatch("test: bvh query", program, rays.size());
    gl::finish();
    out.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const QueryResult& r : results.download<QueryResult>(rays.size())) {
        out.closest.push_back(r.closest);
        out.any.push_back(r.anyHit);
    }
    for (const RayQuery& r : rays) {
        out.cpuClosest.push_back(
            traverseClosest(bvh, out.triangles, r.origin, r.direction, r.tmin, r.tmax));
        out.cpuAny.push_back(
            traverseAny(bvh, out.triangles, r.origin, r.direction, r.tmin, r.tmax));
    }
    return out;
}

GpuTrace traceOnGpu(const Positions& mesh, const std::vector<RayQuery>& rays,
                    const BvhBuildOptions& options = {}) {
    return traceOnGpu(buildBvh(mesh, options), mesh, rays);
}

// Bit for bit: the GPU's answers are the CPU twin's.
void expectSameAsCpuTwin(const char* name, const GpuTrace& t) {
    size_t different = 0;
    for (size_t i = 0; i < t.closest.size(); ++i) {
        const gpu::GpuHit &g = t.closest[i], &c = t.cpuClosest[i];
        const bool same = g.triangle == c.triangle &&
                          gpu::floatToBits(g.t) == gpu::floatToBits(c.t) &&
                          gpu::floatToBits(g.b1) == gpu::floatToBits(c.b1) &&
                          gpu::floatToBits(g.b2) == gpu::floatToBits(c.b2) &&
                          t.any[i] == uint32_t(t.cpuAny[i]);
        if (!same && different++ < 5)
            ADD_FAILURE() << name << ": ray " << i << ": GPU triangle " << g.triangle << " t "
                          << g.t << " any " << t.any[i] << ", CPU twin triangle " << c.triangle
                          << " t " << c.t << " any " << t.cpuAny[i];
    }
    EXPECT_EQ(different, 0u) << name << ": rays whose GPU answer differs from the CPU twin's";
}

// Traces on the GPU, compares with brute force and with the CPU twin, and prints the
// measured ulps.
test::HitReport expectGpuMatches(const char* name, const Positions& mesh,
                                 const std::vector<RayQuery>& rays,
                                 const BvhBuildOptions& options = {}) {
    const GpuTrace t = traceOnGpu(mesh, rays, options);
    const test::HitReport report =
        test::compareHits(rays, t.closest, t.any, t.triangles, test::kGpuHits);
    EXPECT_EQ(report.failures, 0u) << name << ": " << report.summary();
    expectSameAsCpuTwin(name, t);
    std::printf("%-22s %6zu triangles: %s; %.0f rays/s\n", name, mesh.size() / 3,
                report.summary().c_str(), double(rays.size()) / t.seconds);
    return report;
}

std::vector<RayQuery> mixedRays(const Positions& mesh, size_t count, uint64_t seed,
                                glm::vec3 lo, glm::vec3 hi) {
    auto rays = test::raysAtFeatures(mesh, count / 2, seed, lo, hi);
    for (const RayQuery& r : test::randomRays(count - count / 2, seed + 1, lo, hi))
        rays.push_back(r);
    return rays;
}

void expectAllHit(const GpuTrace& t) {
    size_t misses = 0, anyMisses = 0;
    for (size_t i = 0; i < t.closest.size(); ++i) {
        misses += t.closest[i].triangle == NO_HIT;
        anyMisses += t.any[i] == 0;
    }
    EXPECT_EQ(misses, 0u);
    EXPECT_EQ(anyMisses, 0u);
}

TEST(BvhGpuTrace, RandomSoupMatchesBruteForce) {
    const Positions soup = test::randomSoup(2000, 61);
    auto rays = test::randomRays(3000, 62, glm::vec3(-1.5f), glm::vec3(1.5f));
    for (const RayQuery& r :
         test::randomRays(1000, 63, glm::vec3(-1), glm::vec3(1), 0.2f, 0.6f))
        rays.push_back(r);
    const test::HitReport report = expectGpuMatches("soup", soup, rays);
    EXPECT_GT(report.hits, 1000u);
}

TEST(BvhGpuTrace, ClosedSphereIsHitFromInside) {
    const glm::vec3 center(0.2f, 0.1f, -0.3f);
    const Positions sphere = test::tessellatedSphere(24, 48, 1.0f, center);
    const auto rays = test::raysFromInside(sphere, 4000, 64, center, 0.7f);
    expectGpuMatches("sphere from inside", sphere, rays);
    expectAllHit(traceOnGpu(sphere, rays));
}

TEST(BvhGpuTrace, ClosedCubeIsHitAlongExactLatticeDirections) {
    const Positions cube = test::tessellatedCube(4, 1.0f);
    std::vector<RayQuery> rays;
    const float steps[] = {-1.0f, -0.5f, -0.25f, 0.0f, 0.25f, 0.5f, 1.0f};
    for (float x : steps)
        for (float y : steps)
            for (float z : steps)
                if (x != 0.0f || y != 0.0f || z != 0.0f) {
                    rays.push_back({glm::vec3(0.0f), 0.0f, glm::vec3(x, y, z), 3.0e38f});
                    rays.push_back({glm::vec3(0.0f, 0.5f, -0.5f), 0.0f,
                                    glm::vec3(x, y, z), 3.0e38f});
                }
    expectGpuMatches("cube lattice", cube, rays);
    expectAllHit(traceOnGpu(cube, rays));
}

TEST(BvhGpuTrace, FanAroundOneVertexAtItsSharedVertexAndEdges) {
    const glm::vec3 center(0.1f, -0.2f, 0.3f);
    const Positions fan = test::vertexFan(64, 1.0f, center);
    auto rays = mixedRays(fan, 2000, 65, glm::vec3(-1.5f), glm::vec3(1.5f));
    test::TestRng rng(66);
    for (int i = 0; i < 500; ++i) {  // exactly at the vertex all 64 triangles share
        const glm::vec3 o = rng.inBox(glm::vec3(-1.5f), glm::vec3(1.5f));
        rays.push_back({o, 0.0f, center - o, 3.0e38f});
    }
    const test::HitReport report = expectGpuMatches("fan", fan, rays);
    EXPECT_GT(report.hits, 1000u);
}

TEST(BvhGpuTrace, CoplanarOverlapsAndSlivers) {
    const Positions coplanar = test::coplanarOverlaps(300, 67);
    expectGpuMatches("coplanar overlaps", coplanar,
                     mixedRays(coplanar, 2000, 68, glm::vec3(-1.0f), glm::vec3(1.0f)));
    const Positions needles = test::slivers(1000, 69);
    expectGpuMatches("slivers", needles,
                     mixedRays(needles, 2000, 70, glm::vec3(-1.5f), glm::vec3(1.5f)));
}

TEST(BvhGpuTrace, LargeAndSmallScenes) {
    for (float scale : {1e4f, 1e-3f}) {
        SCOPED_TRACE(::testing::Message() << "scale " << scale);
        const Positions soup = test::transformed(test::randomSoup(1500, 71), scale);
        expectGpuMatches(
            scale > 1 ? "soup x1e4" : "soup x1e-3", soup,
            mixedRays(soup, 2000, 72, glm::vec3(-1.5f * scale), glm::vec3(1.5f * scale)));
        const Positions sphere = test::tessellatedSphere(16, 32, scale);
        const auto inside =
            test::raysFromInside(sphere, 1500, 73, glm::vec3(0), 0.7f * scale);
        expectGpuMatches(scale > 1 ? "sphere x1e4" : "sphere x1e-3", sphere, inside);
        expectAllHit(traceOnGpu(sphere, inside));
    }
}

TEST(BvhGpuTrace, TreeAtTheDepthCapKeepsEveryStackEntry) {
    // Rays along +x through a chain whose BVH is BVH_MAX_DEPTH deep: one stack entry
    // per level, 59 at the bottom, within BVH_STACK_SIZE.
    const Positions chain = test::deepChain(120);
    const BvhBuildOptions options{.bins = 2};
    test::TestRng rng(76);
    std::vector<RayQuery> rays;
    for (int i = 0; i < 500; ++i) {
        const glm::vec3 o(-1.0f, rng.uniform(0.0f, 0.5f), rng.uniform(0.0f, 0.5f));
        rays.push_back(
            {o, std::ldexp(rng.uniform(), int(rng.next() % 100)), {1, 0, 0}, 3e38f});
    }
    EXPECT_EQ(traceOnGpu(chain, rays, options).depth, BVH_MAX_DEPTH);
    const test::HitReport report =
        expectGpuMatches("chain at depth cap", chain, rays, options);
    EXPECT_EQ(report.hits, rays.size());
}

TEST(BvhGpuTrace, WideTreeAtTheStackBoundMatchesTheCpuTwin) {
    // A hand-made tree whose wide collapse needs exactly BVH_STACK_SIZE entries
    // (tests/support/bvh/test_trees.h): the deepest stack a ray can build, on the GPU.
    const test::Caterpillar c = test::caterpillar(BVH_MAX_DEPTH - 2);
    ASSERT_EQ(c.bvh.wide.stackNeed, BVH_STACK_SIZE);
    const auto rays = test::caterpillarRays(77);
    const GpuTrace t = traceOnGpu(c.bvh, c.positions, rays);
    const test::HitReport report =
        test::compareHits(rays, t.closest, t.any, t.triangles, test::kGpuHits);
    EXPECT_EQ(report.failures, 0u) << report.summary();
    EXPECT_GE(report.hits, 100u);
    expectSameAsCpuTwin("caterpillar", t);
}

TEST(BvhGpuTrace, EmptySceneMissesEverything) {
    const auto rays = test::randomRays(100, 74, glm::vec3(-1), glm::vec3(1));
    const GpuTrace t = traceOnGpu({}, rays);
    for (size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(t.closest[i].triangle, NO_HIT);
        EXPECT_EQ(t.closest[i].t, rays[i].tmax);
        EXPECT_EQ(t.any[i], 0u);
    }
}

TEST(BvhGpuTrace, RayOffsetMatchesTheCppTwinBitForBit) {
    test::gpuContext();
    test::TestRng rng(75);
    std::vector<glm::vec4> queries;
    std::vector<glm::vec3> expected;
    for (float scale : {1e-3f, 1.0f, 1e4f, 1e5f, 1e7f}) {  // up to survey coordinates (issue 20)
        for (int i = 0; i < 1000; ++i) {
            const float radius = scale * (i % 2 ? 1e-3f : 1.0f);
            const glm::vec3 p = radius * rng.uniform() * rng.unitVector();
            const glm::vec3 n = rng.unitVector();
            queries.push_back(glm::vec4(p, scale));
            queries.push_back(glm::vec4(n, 0.0f));
            expected.push_back(offsetRayOrigin(p, n, scale));
        }
    }
    const size_t count = expected.size();
    gl::Buffer in = gl::Buffer::of(queries);
    gl::Buffer out(count * sizeof(glm::vec4));
    in.bindStorage(BINDING_TEST_IN);
    out.bindStorage(BINDING_TEST_OUT);
    gl::ComputeProgram program("tests/ray_offset_query.comp");
    program.set("u_count", static_cast<GLuint>(count));
    gl::dispatch("test: ray offset", program, count);
    const auto got = out.download<glm::vec4>(count);
    size_t different = 0;
    for (size_t i = 0; i < count; ++i) different += glm::vec3(got[i]) != expected[i];
    EXPECT_EQ(different, 0u);
}

}  // namespace
}  // namespace pf
