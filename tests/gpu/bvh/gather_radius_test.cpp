// lib/gather_radius.glsl through shaders/tests/gather_radius_query.comp: the radius a
// photon-map query gathers within stops at the nearest surface straight above the
// query point, and is the estimator's radius everywhere else. The answers are the
// analytic distances of the scene's planes (within a few ulps of the offset origin).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bvh/bvh_builder.h"
#include "bvh/ray_offset.h"
#include "gl/buffer.h"
#include "gl/buffer_texture.h"
#include "gl/compute_program.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"
#include "support/bvh/gpu_bvh.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

using test::Positions;

struct Query {
    glm::vec4 position;  // xyz, w offset scale
    glm::vec4 normal;    // xyz unit geometric normal, w the estimator's radius
};

// Two triangles spanning the square [x0, x1] x [z0, z1] at height y.
Positions squareAt(float x0, float x1, float z0, float z1, float y) {
    return {{x0, y, z0}, {x1, y, z0}, {x1, y, z1}, {x0, y, z0}, {x1, y, z1}, {x0, y, z1}};
}

std::vector<float> gatherRadii(const Positions& scene, const std::vector<Query>& queries) {
    test::gpuContext();
    const test::BoundBvh bvh(scene, buildBvh(scene));
    gl::Buffer in = gl::Buffer::of(queries);
    gl::Buffer out(queries.size() * sizeof(float));
    in.bindStorage(BINDING_TEST_IN);
    out.bindStorage(BINDING_TEST_OUT);
    static gl::ComputeProgram program("tests/gather_radius_query.comp");
    program.set("u_count", static_cast<GLuint>(queries.size()));
    gl::dispatch("test: gather radius", program, queries.size());
    gl::finish();
    return out.download<float>(queries.size());
}

// A floor at y = 0 (2 x 2) and a cover 0.05 above its left half.
Positions floorUnderACover() {
    return test::concat(squareAt(-1, 1, -1, 1, 0), squareAt(-1, 0, -1, 1, 0.05f));
}

Query floorQuery(float x, float z, float radius) {
    const glm::vec3 p(x, 0, z), up(0, 1, 0);
    return {glm::vec4(p, rayOffsetScale({-1, 0, -1}, {1, 0, -1}, {1, 0, 1})), glm::vec4(up, radius)};
}

TEST(GatherRadius, StopsAtACoverCloserThanTheRadius) {
    const std::vector<float> r = gatherRadii(floorUnderACover(), {floorQuery(-0.5f, 0.2f, 0.3f)});
    // The cover's height less the origin's offset (a few ulps of the coordinates).
    EXPECT_NEAR(r[0], 0.05f, 3e-5f);  // the origin sits 1/65536 of the scale above
    EXPECT_LT(r[0], 0.05f);
}

TEST(GatherRadius, KeepsTheRadiusWhereNothingIsAboveOrTheCoverIsFarther) {
    const std::vector<float> r =
        gatherRadii(floorUnderACover(), {
                                            floorQuery(0.5f, 0.2f, 0.3f),    // open floor
                                            floorQuery(0.02f, 0.0f, 0.3f),   // beside the cover's edge
                                            floorQuery(-0.5f, 0.2f, 0.04f),  // radius under the height
                                        });
    EXPECT_EQ(r[0], 0.3f);
    EXPECT_EQ(r[1], 0.3f);  // the cover is 0.02 away sideways, not above: not looked for
    EXPECT_EQ(r[2], 0.04f);
}

TEST(GatherRadius, LooksAlongTheQuerysSideOnly) {
    // The cover's underside, looking down: the floor 0.05 below. Its top side, looking
    // up: nothing.
    const glm::vec3 p(-0.5f, 0.05f, 0.2f);
    const float scale = rayOffsetScale({-1, 0.05f, -1}, {0, 0.05f, -1}, {0, 0.05f, 1});
    const std::vector<float> r =
        gatherRadii(floorUnderACover(), {{glm::vec4(p, scale), glm::vec4(0, -1, 0, 0.3f)},
                                         {glm::vec4(p, scale), glm::vec4(0, 1, 0, 0.3f)}});
    EXPECT_NEAR(r[0], 0.05f, 3e-5f);  // the origin sits 1/65536 of the scale above
    EXPECT_EQ(r[1], 0.3f);
}

TEST(GatherRadius, AZeroOrInfiniteRadiusIsReturnedAsItIs) {
    const std::vector<float> r =
        gatherRadii(floorUnderACover(), {floorQuery(-0.5f, 0.2f, 0.0f), floorQuery(-0.5f, 0.2f, INFINITY)});
    EXPECT_EQ(r[0], 0.0f);
    EXPECT_TRUE(std::isinf(r[1]));
}

}  // namespace
}  // namespace pf
