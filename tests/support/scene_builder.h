// Scenes built in code for analytic tests: quads, lights and a camera, filled into
// pf::Scene the way the glTF loader fills it.
#pragma once

#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene.h"

namespace pf::test {

// A grey Lambertian material of this albedo.
inline Material diffuse(float albedo) {
    Material m;
    m.baseColor = glm::vec3(albedo);
    return m;
}

class SceneBuilder {
public:
    uint32_t material(const Material& m) {
        m_scene.materials.push_back(m);
        return uint32_t(m_scene.materials.size() - 1);
    }
    // A quad with corners a, b, c, d (counter-clockwise seen from the front).
    SceneBuilder& quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, uint32_t material) {
        triangle(a, b, c, material);
        triangle(a, c, d, material);
        return *this;
    }
    // The six faces of the axis-aligned box [lo, hi], facing in (a closed room) or out
    // (a solid).
    enum class Facing { kInward, kOutward };
    SceneBuilder& box(glm::vec3 lo, glm::vec3 hi, uint32_t material, Facing facing) {
        const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                                {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
        const int faces[6][4] = {{0, 1, 2, 3}, {5, 4, 7, 6}, {4, 0, 3, 7}, {1, 5, 6, 2}, {4, 5, 1, 0}, {3, 2, 6, 7}};
        for (const auto& f : faces) {
            if (facing == Facing::kInward) quad(c[f[0]], c[f[1]], c[f[2]], c[f[3]], material);
            else quad(c[f[0]], c[f[3]], c[f[2]], c[f[1]], material);
        }
        return *this;
    }
    SceneBuilder& triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material) {
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        for (glm::vec3 p : {a, b, c}) {
            m_scene.positions.push_back(p);
            m_scene.normals.push_back(n);
            m_scene.uvs.emplace_back(0.0f);
            m_scene.bounds.extend(p);
        }
        m_scene.materialIndex.push_back(material);
        m_scene.hasVertexNormals.push_back(0);
        return *this;
    }
    SceneBuilder& light(const PunctualLight& l) {
        m_scene.lights.push_back(l);
        return *this;
    }
    SceneBuilder& camera(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float yfov) {
        Camera c;
        c.worldFromCamera = glm::inverse(glm::lookAt(eye, target, up));
        c.yfov = yfov;
        m_scene.cameras.push_back(c);
        return *this;
    }
    Scene build() const { return m_scene; }

private:
    Scene m_scene;
};

}  // namespace pf::test
