// Walls beside a photon-map query (lib/gather_walls.glsl, lib/gather_radius.glsl's
// findGatherWalls) through shaders/tests/gather_walls_query.comp: the walls found
// against a BVH, the photons gathered before them, and the part of the disc before them
// against its analytic area (one wall: the circular segment) or a fine grid's count (a
// corner). A floor lit evenly beside a wall whose face (and whose far side) is brighter:
// the estimate with walls is the floor's own density within the lattice's error; without
// them it is far too bright — the bright line along a room's inner corner and the light
// through a thin wall.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bvh/bvh_builder.h"
#include "bvh/ray_offset.h"
#include "gl/buffer.h"
#include "gl/buffer_texture.h"
#include "gl/compute_program.h"
#include "gl/dispatch.h"
#include "knn_harness.h"
#include "shared/bindings.h"
#include "support/bvh/gpu_bvh.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

using test::Positions;

constexpr float kPi = 3.14159265358979f;
constexpr float kSpacing = 0.0125f;               // photon lattice spacing
constexpr float kFloorDensity = 1.0f / (kSpacing * kSpacing);  // flux per unit area where the query is

struct WallQuery {
    glm::vec4 position;  // xyz, w offset scale
    glm::vec4 normal;    // xyz unit geometric normal, w the gather radius
    glm::vec4 options;   // x the rays' angle, y how far walls are looked for, z the cover distance
};

struct WallResult {
    uint32_t walls = 0, photons = 0;
    bool truncated = false;
    float flux = 0, fraction = 0;
    glm::vec4 firstWall{0};
    // The irradiance the gather estimates: its flux over the disc's part before the walls.
    float density(float radius) const { return flux / (kPi * radius * radius * fraction); }
};

// The floor y = 0 over [-1, 1]², with walls added by the cases.
Positions floorSquare() {
    return {{-1, 0, -1}, {1, 0, 1}, {1, 0, -1}, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}};
}
// The plane x = at, z in [-1, 1], y in [bottom, 1]: a thin wall through the floor (or,
// from bottom > 0, standing a gap above it).
Positions wallAtX(float at, float bottom = -0.5f) {
    return {{at, bottom, -1}, {at, 1, -1}, {at, 1, 1}, {at, bottom, -1}, {at, 1, 1}, {at, bottom, 1}};
}
Positions wallAtZ(float at) {
    return {{-1, -0.5f, at}, {1, -0.5f, at}, {1, 1, at}, {-1, -0.5f, at}, {1, 1, at}, {-1, 1, at}};
}

// Photons on a lattice: the floor's power 1 on the query's side (x < wallX, z < wallZ)
// and 3 beyond a wall (the lit outside); each wall's face toward the query power 3 up
// to y = 0.6, arriving from the query's side and from above (so the floor's side filter
// takes them).
std::vector<gpu::GpuPhoton> roomPhotons(float wallX, float wallZ) {
    std::vector<gpu::GpuPhoton> photons;
    const int n = int(std::lround(2.0f / kSpacing));
    auto at = [](int i) { return -1.0f + (float(i) + 0.5f) * kSpacing; };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const float x = at(i), z = at(j);
            const bool inside = x < wallX && z < wallZ;
            photons.push_back(test::makePhoton({x, 0, z}, glm::vec3(inside ? 1.0f : 3.0f),
                                               glm::normalize(glm::vec3(0.2f, -1, 0.1f)), 0));
        }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j * kSpacing < 0.6f; ++j) {
            const float y = (float(j) + 0.5f) * kSpacing, s = at(i);
            if (wallX < 1 && s < wallZ)
                photons.push_back(
                    test::makePhoton({wallX, y, s}, glm::vec3(3), glm::normalize(glm::vec3(1, -1, 0)), 0));
            if (wallZ < 1 && s < wallX)
                photons.push_back(
                    test::makePhoton({s, y, wallZ}, glm::vec3(3), glm::normalize(glm::vec3(0, -1, 1)), 0));
        }
    return photons;
}

std::vector<WallResult> runWallQueries(const Positions& scene, const std::vector<gpu::GpuPhoton>& photons,
                                       const std::vector<WallQuery>& queries, bool findWalls) {
    test::gpuContext();
    const test::BoundBvh bvh(scene, buildBvh(scene));
    test::KnnPhotonMap map(photons, test::gridOver(photons, 0.05f));
    map.bind();
    gl::Buffer in = gl::Buffer::of(queries);
    constexpr size_t kStride = 12;
    gl::Buffer out(queries.size() * kStride * sizeof(uint32_t));
    in.bindStorage(BINDING_TEST_IN);
    out.bindStorage(BINDING_TEST_OUT);
    static gl::ComputeProgram program("tests/gather_walls_query.comp");
    program.set("u_count", static_cast<GLuint>(queries.size()));
    program.set("u_findWalls", static_cast<GLuint>(findWalls ? 1 : 0));
    gl::dispatch("test: gather walls", program, queries.size());
    gl::finish();
    const std::vector<uint32_t> raw = out.download<uint32_t>(queries.size() * kStride);
    std::vector<WallResult> results(queries.size());
    for (size_t q = 0; q < queries.size(); ++q) {
        const uint32_t* r = raw.data() + q * kStride;
        WallResult& w = results[q];
        w.walls = r[0];
        w.photons = r[1];
        w.truncated = r[2] != 0;
        w.flux = gpu::bitsToFloat(r[3]);
        w.fraction = gpu::bitsToFloat(r[6]);
        w.firstWall = {gpu::bitsToFloat(r[7]), gpu::bitsToFloat(r[8]), gpu::bitsToFloat(r[9]), gpu::bitsToFloat(r[10])};
    }
    return results;
}

WallQuery floorQuery(float x, float z, float radius, float angle) {
    const float scale = rayOffsetScale({-1, 0, -1}, {1, 0, 1}, {1, 0, -1});
    return {glm::vec4(x, 0, z, scale), glm::vec4(0, 1, 0, radius), glm::vec4(angle, radius, 1e30f, 0)};
}

// The part of the disc of radius r about (x, z) with x' < wallX and z' < wallZ, counted
// on a fine grid (independent of the shader's angular integration).
double clippedDiscFraction(double x, double z, double r, double wallX, double wallZ) {
    const int n = 2000;
    long inside = 0, kept = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double u = -r + (i + 0.5) * 2 * r / n, v = -r + (j + 0.5) * 2 * r / n;
            if (u * u + v * v > r * r) continue;
            ++inside;
            kept += (x + u < wallX && z + v < wallZ);
        }
    return double(kept) / double(inside);
}

constexpr float kRadius = 0.4f;
constexpr float kWallX = 0.3f;

TEST(GatherWalls, AThinWallIsFoundAndItsPhotonsAndThoseBeyondItAreLeftOut) {
    const Positions scene = test::concat(floorSquare(), wallAtX(kWallX));
    const std::vector<gpu::GpuPhoton> photons = roomPhotons(kWallX, 2.0f);
    std::vector<WallQuery> queries;
    for (float x : {0.0f, 0.1f, 0.2f, 0.25f})
        for (float angle : {0.0f, 0.7f, 2.1f, 4.0f}) queries.push_back(floorQuery(x, 0.05f, kRadius, angle));
    const std::vector<WallResult> with = runWallQueries(scene, photons, queries, true);
    const std::vector<WallResult> without = runWallQueries(scene, photons, queries, false);
    for (size_t q = 0; q < queries.size(); ++q) {
        SCOPED_TRACE(testing::Message() << "query x " << queries[q].position.x << " angle " << queries[q].options.x);
        const WallResult& w = with[q];
        ASSERT_EQ(w.walls, 1u);
        EXPECT_FALSE(w.truncated);
        EXPECT_NEAR(w.firstWall.x, 1.0f, 1e-4f);
        // The wall's distance less the margin, GATHER_WALL_MARGIN x the reach.
        const float e = kWallX - queries[q].position.x;
        EXPECT_NEAR(w.firstWall.w, e - GATHER_WALL_MARGIN * kRadius, 2e-5f);
        const float theta = 2.0f * std::acos(w.firstWall.w / kRadius);
        EXPECT_NEAR(w.fraction, 1.0f - (theta - std::sin(theta)) / (2.0f * kPi), 2e-4f);
        EXPECT_NEAR(w.density(kRadius), kFloorDensity, 0.03f * kFloorDensity);
        // Without walls the wall's face and the far floor fill the disc.
        EXPECT_EQ(without[q].fraction, 1.0f);
        EXPECT_GT(without[q].density(kRadius), 1.5f * kFloorDensity);
    }
}

// The rays run GATHER_WALL_LIFT x the radius above the plane: a wall set 0.01 above
// the floor (caustic_ring's ring stands 1 mm above its plane) is a wall; one standing
// higher than that is a cover the disc passes under.
TEST(GatherWalls, AWallAGapAboveTheFloorIsAWallUpToTheLift) {
    const std::vector<gpu::GpuPhoton> photons = roomPhotons(kWallX, 2.0f);
    const std::vector<WallQuery> queries = {floorQuery(0.1f, 0.0f, kRadius, 0.0f),
                                            floorQuery(0.1f, 0.0f, kRadius, 2.0f)};
    for (const WallResult& w :
         runWallQueries(test::concat(floorSquare(), wallAtX(kWallX, 0.01f)), photons, queries, true)) {
        EXPECT_EQ(w.walls, 1u);
        EXPECT_NEAR(w.density(kRadius), kFloorDensity, 0.03f * kFloorDensity);
    }
    const float above = 2.0f * GATHER_WALL_LIFT * kRadius;
    for (const WallResult& w :
         runWallQueries(test::concat(floorSquare(), wallAtX(kWallX, above)), photons, queries, true))
        EXPECT_EQ(w.walls, 0u);
    // Under a cover 0.02 above, the rays run GATHER_WALL_LIFT x 0.02 up: under a wall 0.015 up.
    std::vector<WallQuery> covered = queries;
    for (WallQuery& q : covered) q.options.z = 0.02f;
    for (const WallResult& w :
         runWallQueries(test::concat(floorSquare(), wallAtX(kWallX, 0.015f)), photons, covered, true))
        EXPECT_EQ(w.walls, 0u);
}

TEST(GatherWalls, AnInnerCornersTwoWallsAreBothFoundAndTheDiscCutByBoth) {
    const float wallZ = 0.25f;
    const Positions scene = test::concat(test::concat(floorSquare(), wallAtX(kWallX)), wallAtZ(wallZ));
    const std::vector<gpu::GpuPhoton> photons = roomPhotons(kWallX, wallZ);
    std::vector<WallQuery> queries;
    // (0.28, -0.1): 0.02 from one wall, 0.35 from the other, whose rays the near wall
    // mostly stops: the rays along the near wall find it.
    for (glm::vec2 p :
         {glm::vec2(0.15f, 0.1f), glm::vec2(0.25f, 0.2f), glm::vec2(0.0f, 0.15f), glm::vec2(0.28f, -0.1f)})
        for (float angle : {0.3f, 1.0f, 2.5f, 5.5f}) queries.push_back(floorQuery(p.x, p.y, kRadius, angle));
    const std::vector<WallResult> with = runWallQueries(scene, photons, queries, true);
    const std::vector<WallResult> without = runWallQueries(scene, photons, queries, false);
    for (size_t q = 0; q < queries.size(); ++q) {
        const glm::vec3 p(queries[q].position);
        SCOPED_TRACE(testing::Message() << "query " << p.x << ", " << p.z << " angle " << queries[q].options.x);
        const WallResult& w = with[q];
        ASSERT_EQ(w.walls, 2u);
        EXPECT_FALSE(w.truncated);
        const double margin = GATHER_WALL_MARGIN * kRadius;
        EXPECT_NEAR(w.fraction, clippedDiscFraction(p.x, p.z, kRadius, kWallX - margin, wallZ - margin), 1e-3);
        EXPECT_NEAR(w.density(kRadius), kFloorDensity, 0.03f * kFloorDensity);
        EXPECT_GT(without[q].density(kRadius), 1.5f * kFloorDensity);
    }
}

TEST(GatherWalls, NoWallWhereTheSurfaceMetIsNearlyTheQuerysPlaneOrFartherThanTheReach) {
    // A ramp rising at 20 degrees from x = 0.3 (|cos| to the floor's normal 0.94, above
    // GATHER_WALL_PARALLEL): the floor curving up, not a wall.
    const float rise = std::tan(20.0f * kPi / 180.0f);
    const Positions ramp = {{0.3f, 0, -1}, {1, 0.7f * rise, 1}, {1, 0.7f * rise, -1},
                            {0.3f, 0, -1}, {0.3f, 0, 1},       {1, 0.7f * rise, 1}};
    const Positions scene = test::concat(floorSquare(), ramp);
    const std::vector<gpu::GpuPhoton> photons = roomPhotons(2.0f, 2.0f);
    const std::vector<WallResult> r = runWallQueries(
        scene, photons, {floorQuery(0.1f, 0.0f, kRadius, 0.0f), floorQuery(0.1f, 0.0f, kRadius, 1.1f)}, true);
    for (const WallResult& w : r) {
        EXPECT_EQ(w.walls, 0u);
        EXPECT_EQ(w.fraction, 1.0f);
    }
    // A wall 0.8 away: beyond what rays of reach 0.4 / cos 45 degrees meet.
    const std::vector<WallResult> far = runWallQueries(test::concat(floorSquare(), wallAtX(kWallX)), photons,
                                                       {floorQuery(-0.5f, 0.0f, kRadius, 0.0f)}, true);
    EXPECT_EQ(far[0].walls, 0u);
    EXPECT_EQ(far[0].fraction, 1.0f);
    EXPECT_NEAR(far[0].density(kRadius), kFloorDensity, 0.03f * kFloorDensity);
}

}  // namespace
}  // namespace pf
