#include "generated_scenes.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace pf::bench {
namespace {

constexpr float kPi = 3.14159265358979f;

uint32_t addMaterial(Scene& s, float albedo, bool doubleSided) {
    Material m;
    m.name = "diffuse " + std::to_string(albedo);
    m.baseColor = glm::vec3(albedo);
    m.doubleSided = doubleSided;
    s.materials.push_back(m);
    return uint32_t(s.materials.size() - 1);
}

void addTriangle(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (glm::vec3 p : {a, b, c}) {
        s.positions.push_back(p);
        s.normals.push_back(n);
        s.uvs.emplace_back(0.0f);
        s.bounds.extend(p);
    }
    s.materialIndex.push_back(material);
    s.hasVertexNormals.push_back(0);
}

void addQuad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, uint32_t material) {
    addTriangle(s, a, b, c, material);
    addTriangle(s, a, c, d, material);
}

void addCamera(Scene& s, glm::vec3 eye, glm::vec3 target, glm::vec3 up, float yfov) {
    Camera c;
    c.name = "camera";
    c.worldFromCamera = glm::inverse(glm::lookAt(eye, target, up));
    c.yfov = yfov;
    s.cameras.push_back(c);
}

}  // namespace

size_t appendUvSphere(Scene& s, glm::vec3 centre, float radius, int segments, int rings, uint32_t material,
                      bool inward) {
    auto at = [&](int ring, int seg) {
        const float theta = kPi * float(ring) / float(rings), phi = 2.0f * kPi * float(seg) / float(segments);
        return centre + radius * glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                                           std::sin(theta) * std::sin(phi));
    };
    const size_t before = s.triangleCount();
    auto tri = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c) {
        if (inward) addTriangle(s, a, c, b, material);
        else addTriangle(s, a, b, c, material);
    };
    for (int r = 0; r < rings; ++r)
        for (int g = 0; g < segments; ++g) {
            const glm::vec3 a = at(r, g), b = at(r, g + 1), c = at(r + 1, g + 1), d = at(r + 1, g);
            // Outward winding seen from outside: a (upper left), d, c, b.
            if (r > 0) tri(a, b, d);               // no triangle at the north pole's degenerate edge
            if (r < rings - 1) tri(b, c, d);       // nor at the south pole's
        }
    return s.triangleCount() - before;
}

int sphereSegmentsFor(size_t triangles) {
    // 2 segments (rings - 1) with rings = segments / 2: about segments^2 - 2 segments.
    const double n = 1.0 + std::sqrt(1.0 + double(triangles));
    return std::max(4, int(std::lround(n / 2.0)) * 2);
}

Scene sphereRoom(size_t sphereTriangles) {
    Scene s;
    s.sourcePath = "generated: sphere room, " + std::to_string(sphereTriangles) + " sphere triangles";
    const uint32_t wall = addMaterial(s, 0.7f, false), ball = addMaterial(s, 0.6f, false);
    const glm::vec3 lo(-2.0f, 0.0f, -2.0f), hi(2.0f, 3.0f, 2.0f);
    const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                            {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    // Six inward-facing quads.
    addQuad(s, c[0], c[1], c[2], c[3], wall);
    addQuad(s, c[5], c[4], c[7], c[6], wall);
    addQuad(s, c[4], c[0], c[3], c[7], wall);
    addQuad(s, c[1], c[5], c[6], c[2], wall);
    addQuad(s, c[4], c[5], c[1], c[0], wall);
    addQuad(s, c[3], c[2], c[6], c[7], wall);
    const int segments = sphereSegmentsFor(sphereTriangles);
    appendUvSphere(s, {0.0f, 1.0f, 0.0f}, 0.9f, segments, segments / 2, ball, false);
    PunctualLight l;
    l.name = "ceiling point light";
    l.position = {0.3f, 2.7f, 0.6f};
    l.intensity = glm::vec3(6.0f);
    s.lights.push_back(l);
    addCamera(s, {0.0f, 1.4f, 1.95f}, {0.0f, 1.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 0.9f);
    return s;
}

Scene integratingSphere(float radius, float albedo, int segments, float spotOuterAngle, float spotInnerAngle,
                        float intensityWattsPerSr) {
    Scene s;
    s.sourcePath = "generated: integrating sphere with a narrow spot";
    const uint32_t wall = addMaterial(s, albedo, true);
    appendUvSphere(s, glm::vec3(0.0f), radius, segments, segments / 2, wall, true);
    PunctualLight l;
    l.type = PunctualLight::Type::kSpot;
    l.name = "narrow spot";
    l.position = glm::vec3(0.0f);
    l.direction = {0.0f, 0.0f, 1.0f};  // behind the camera, which looks down -z
    l.intensity = glm::vec3(intensityWattsPerSr);
    l.outerConeAngle = spotOuterAngle;
    l.innerConeAngle = spotInnerAngle;
    s.lights.push_back(l);
    addCamera(s, glm::vec3(0.0f), {0.0f, 0.0f, -1.0f}, {0.0f, 1.0f, 0.0f}, 0.8f);
    return s;
}

Scene floorUnderDirectionalLight(float elevationRadians, float irradiance, float albedo) {
    Scene s;
    s.sourcePath = "generated: floor under a directional light";
    const uint32_t floor = addMaterial(s, albedo, false);
    addQuad(s, {-50, 0, -50}, {-50, 0, 50}, {50, 0, 50}, {50, 0, -50}, floor);
    PunctualLight l;
    l.type = PunctualLight::Type::kDirectional;
    l.name = "sun";
    l.direction = glm::normalize(glm::vec3(std::cos(elevationRadians), -std::sin(elevationRadians), 0.0f));
    l.intensity = glm::vec3(irradiance);
    s.lights.push_back(l);
    // Straight down from 2 m: every pixel sees the floor.
    addCamera(s, {0.0f, 2.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 0.8f);
    return s;
}

Scene scaledScene(const Scene& base, float k) {
    Scene s = base;
    for (auto& p : s.positions) p *= k;
    s.bounds.min *= k;
    s.bounds.max *= k;
    for (auto& c : s.cameras) c.worldFromCamera[3] = glm::vec4(glm::vec3(c.worldFromCamera[3]) * k, 1.0f);
    for (auto& l : s.lights) l.position *= k;
    return s;
}

}  // namespace pf::bench
