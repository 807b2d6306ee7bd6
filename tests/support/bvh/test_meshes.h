// Meshes and rays for the BVH tests, shared by tests/unit/bvh and tests/gpu/bvh
// (library photonfarm_bvh_test_support).
// Closed meshes share their vertices bit for bit (each vertex is computed once and
// indexed), so a ray through a shared edge or vertex really is the watertight case.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace pf::test {

// splitmix64: the same numbers on every platform, unlike <random>'s distributions.
class TestRng {
public:
    explicit TestRng(uint64_t seed) : m_state(seed) {}
    uint64_t next();
    float uniform();  // [0, 1)
    float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
    glm::vec3 inBox(glm::vec3 lo, glm::vec3 hi);
    glm::vec3 unitVector();

private:
    uint64_t m_state;
};

using Positions = std::vector<glm::vec3>;  // three vertices per triangle

// A ray query in the layout of the GPU test's input (vec4 origin.w = tmin, vec4
// direction.w = tmax).
struct RayQuery {
    glm::vec3 origin;
    float tmin;
    glm::vec3 direction;
    float tmax;
};
static_assert(sizeof(RayQuery) == 32);

// Random triangles in [-extent, extent]^3, edge lengths up to maxSize.
Positions randomSoup(size_t count, uint64_t seed, float extent = 1.0f,
                     float maxSize = 0.3f);
// Closed UV sphere: triangle fans at the poles, quads split in two elsewhere.
Positions tessellatedSphere(int rings, int segments, float radius,
                            glm::vec3 center = glm::vec3(0));
// Closed surface of the cube [-halfSize, halfSize]^3, cells x cells quads per face.
Positions tessellatedCube(int cells, float halfSize);
// A closed disc of `count` triangles around one shared vertex, in a tilted plane.
Positions vertexFan(int count, float radius, glm::vec3 center);
// Triangles that overlap each other in the plane z = planeZ.
Positions coplanarOverlaps(size_t count, uint64_t seed, float planeZ = 0.25f);
// Needles: triangles much longer than wide, some collinear to within rounding.
Positions slivers(size_t count, uint64_t seed);
// `count` unit triangles facing +x at x = 2^i: with 2 bins SAH peels one per level,
// so the BVH reaches the depth cap and a ray along +x through all of them keeps a
// stack entry on every level.
Positions deepChain(int count);
Positions transformed(const Positions& p, float scale, glm::vec3 offset = glm::vec3(0));
Positions concat(const Positions& a, const Positions& b);

// Random origins in a box, unit directions.
std::vector<RayQuery> randomRays(size_t count, uint64_t seed, glm::vec3 lo, glm::vec3 hi,
                                 float tmin = 0.0f, float tmax = 3.0e38f);
// From random origins in a box, aimed exactly at triangle vertices and at points on
// edges (midpoints and random points), with unnormalised directions target - origin.
std::vector<RayQuery> raysAtFeatures(const Positions& triangles, size_t count,
                                     uint64_t seed, glm::vec3 lo, glm::vec3 hi,
                                     float tmax = 3.0e38f);
// From random origins inside a ball, half in random directions, half aimed at vertices
// and edges of `triangles`.
std::vector<RayQuery> raysFromInside(const Positions& triangles, size_t count,
                                     uint64_t seed, glm::vec3 center, float radius);

}  // namespace pf::test
