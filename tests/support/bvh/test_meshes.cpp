#include "support/bvh/test_meshes.h"

#include <cmath>

namespace pf::test {
namespace {

constexpr float kPi = 3.14159265358979f;

Positions expand(const std::vector<glm::vec3>& vertices,
                 const std::vector<glm::uvec3>& faces) {
    Positions out;
    out.reserve(faces.size() * 3);
    for (const glm::uvec3& f : faces) {
        out.push_back(vertices[f.x]);
        out.push_back(vertices[f.y]);
        out.push_back(vertices[f.z]);
    }
    return out;
}

glm::vec3 featurePoint(const Positions& triangles, TestRng& rng) {
    const size_t t = rng.next() % (triangles.size() / 3);
    const glm::vec3 a = triangles[3 * t + rng.next() % 3];
    const glm::vec3 b = triangles[3 * t + rng.next() % 3];
    switch (rng.next() % 3) {
        case 0:
            return a;  // a vertex
        case 1:
            return 0.5f * a + 0.5f * b;  // an edge midpoint
        default:
            return glm::mix(a, b, rng.uniform());  // a point on an edge
    }
}

}  // namespace

uint64_t TestRng::next() {
    uint64_t z = (m_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

float TestRng::uniform() { return float(next() >> 40) * 0x1.0p-24f; }

glm::vec3 TestRng::inBox(glm::vec3 lo, glm::vec3 hi) {
    return {uniform(lo.x, hi.x), uniform(lo.y, hi.y), uniform(lo.z, hi.z)};
}

glm::vec3 TestRng::unitVector() {
    const float z = uniform(-1.0f, 1.0f);
    const float phi = uniform(0.0f, 2.0f * kPi);
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Positions randomSoup(size_t count, uint64_t seed, float extent, float maxSize) {
    TestRng rng(seed);
    Positions out;
    out.reserve(3 * count);
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3 c = rng.inBox(glm::vec3(-extent), glm::vec3(extent));
        const float size = maxSize * rng.uniform(0.05f, 1.0f);
        for (int k = 0; k < 3; ++k) out.push_back(c + size * rng.unitVector());
    }
    return out;
}

Positions tessellatedSphere(int rings, int segments, float radius, glm::vec3 center) {
    std::vector<glm::vec3> v{center + glm::vec3(0, 0, radius)};
    for (int r = 1; r < rings; ++r) {
        const float theta = kPi * r / rings;
        for (int s = 0; s < segments; ++s) {
            const float phi = 2.0f * kPi * s / segments;
            v.push_back(center + radius * glm::vec3(std::sin(theta) * std::cos(phi),
                                                    std::sin(theta) * std::sin(phi),
                                                    std::cos(theta)));
        }
    }
    v.push_back(center - glm::vec3(0, 0, radius));
    const uint32_t south = static_cast<uint32_t>(v.size() - 1);
    auto ring = [&](int r, int s) {
        return uint32_t(1 + (r - 1) * segments + (s % segments));
    };
    std::vector<glm::uvec3> f;
    for (int s = 0; s < segments; ++s) {
        f.push_back({0, ring(1, s), ring(1, s + 1)});
        f.push_back({south, ring(rings - 1, s + 1), ring(rings - 1, s)});
        for (int r = 1; r + 1 < rings; ++r) {
            f.push_back({ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
            f.push_back({ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
        }
    }
    return expand(v, f);
}

Positions tessellatedCube(int cells, float halfSize) {
    // Every vertex comes from its integer lattice point by one formula, so the faces
    // meeting at a cube edge share bit-identical vertices.
    auto at = [&](int i) {
        return -halfSize + 2.0f * halfSize * float(i) / float(cells);
    };
    Positions out;
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        for (int side : {0, cells}) {
            for (int i = 0; i < cells; ++i)
                for (int j = 0; j < cells; ++j) {
                    glm::vec3 q[4];
                    const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
                    for (int k = 0; k < 4; ++k) {
                        q[k][axis] = at(side);
                        q[k][u] = at(i + di[k]);
                        q[k][w] = at(j + dj[k]);
                    }
                    for (int k : {0, 1, 2, 0, 2, 3}) out.push_back(q[k]);
                }
        }
    }
    return out;
}

Positions vertexFan(int count, float radius, glm::vec3 center) {
    const glm::vec3 e1 = glm::normalize(glm::vec3(1.0f, 0.3f, -0.2f));
    const glm::vec3 e2 = glm::normalize(glm::cross(glm::vec3(0.2f, 0.1f, 1.0f), e1));
    std::vector<glm::vec3> v{center};
    for (int i = 0; i < count; ++i) {
        const float phi = 2.0f * kPi * i / count;
        v.push_back(center + radius * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
    std::vector<glm::uvec3> f;
    for (int i = 0; i < count; ++i)
        f.push_back({0, uint32_t(1 + i), uint32_t(1 + (i + 1) % count)});
    return expand(v, f);
}

Positions coplanarOverlaps(size_t count, uint64_t seed, float planeZ) {
    TestRng rng(seed);
    Positions out;
    for (size_t i = 0; i < count; ++i) {
        const glm::vec2 c(rng.uniform(-0.5f, 0.5f), rng.uniform(-0.5f, 0.5f));
        for (int k = 0; k < 3; ++k) {
            const float phi = rng.uniform(0.0f, 2.0f * kPi);
            out.push_back(
                {c.x + 0.4f * std::cos(phi), c.y + 0.4f * std::sin(phi), planeZ});
        }
    }
    return out;
}

Positions slivers(size_t count, uint64_t seed) {
    TestRng rng(seed);
    Positions out;
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3 a = rng.inBox(glm::vec3(-1.0f), glm::vec3(1.0f));
        const glm::vec3 along = rng.unitVector();
        const glm::vec3 b = a + rng.uniform(0.2f, 1.0f) * along;
        // Third vertex a hair off the segment: widths 1e-7 .. 1e-3, or none at all.
        const float width =
            (i % 4 == 0) ? 0.0f : std::pow(10.0f, rng.uniform(-7.0f, -3.0f));
        const glm::vec3 c = glm::mix(a, b, rng.uniform()) + width * rng.unitVector();
        out.insert(out.end(), {a, b, c});
    }
    return out;
}

Positions deepChain(int count) {
    Positions out;
    for (int i = 0; i < count; ++i) {
        const float x = std::ldexp(1.0f, i);
        out.insert(out.end(), {{x, 0, 0}, {x, 1, 0}, {x, 0, 1}});
    }
    return out;
}

Positions transformed(const Positions& p, float scale, glm::vec3 offset) {
    Positions out;
    out.reserve(p.size());
    for (const glm::vec3& v : p) out.push_back(scale * v + offset);
    return out;
}

Positions concat(const Positions& a, const Positions& b) {
    Positions out = a;
    out.insert(out.end(), b.begin(), b.end());
    return out;
}

std::vector<RayQuery> randomRays(size_t count, uint64_t seed, glm::vec3 lo, glm::vec3 hi,
                                 float tmin, float tmax) {
    TestRng rng(seed);
    std::vector<RayQuery> out;
    out.reserve(count);
    for (size_t i = 0; i < count; ++i)
        out.push_back({rng.inBox(lo, hi), tmin, rng.unitVector(), tmax});
    return out;
}

std::vector<RayQuery> raysAtFeatures(const Positions& triangles, size_t count,
                                     uint64_t seed, glm::vec3 lo, glm::vec3 hi,
                                     float tmax) {
    TestRng rng(seed);
    std::vector<RayQuery> out;
    out.reserve(count);
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3 origin = rng.inBox(lo, hi);
        out.push_back({origin, 0.0f, featurePoint(triangles, rng) - origin, tmax});
    }
    return out;
}

std::vector<RayQuery> raysFromInside(const Positions& triangles, size_t count,
                                     uint64_t seed, glm::vec3 center, float radius) {
    TestRng rng(seed);
    std::vector<RayQuery> out;
    out.reserve(count);
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3 origin = center + radius * rng.uniform() * rng.unitVector();
        const glm::vec3 direction =
            (i % 2 == 0) ? rng.unitVector() : featurePoint(triangles, rng) - origin;
        out.push_back({origin, 0.0f, direction, 3.0e38f});
    }
    return out;
}

}  // namespace pf::test
