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
