#include "scene/gltf_tangents.h"

#include <cmath>

namespace pf::gltf {

glm::vec3 orthogonalTangent(glm::vec3 n, glm::vec3 t) {
    glm::vec3 o = t - n * glm::dot(n, t);
    float len = glm::length(o);
    if (len > 1e-12f && std::isfinite(len)) return o / len;
    // Any direction orthogonal to n (Duff et al. 2017's branchless basis).
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    return glm::vec3(1.0f + sign * n.x * n.x * a, sign * n.x * n.y * a, -sign * n.x);
}

std::vector<glm::vec4> generateTangents(const std::vector<glm::vec3>& positions,
                                        const std::vector<glm::vec3>& normals,
                                        const std::vector<glm::vec2>& uvs,
                                        const std::vector<uint32_t>& triangles) {
    const size_t n = positions.size();
    std::vector<glm::dvec3> dpdu(n, glm::dvec3(0.0)), dpdv(n, glm::dvec3(0.0)), faceNormal(n, glm::dvec3(0.0));
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint32_t i[3] = {triangles[t], triangles[t + 1], triangles[t + 2]};
        const glm::dvec3 e1 = glm::dvec3(positions[i[1]]) - glm::dvec3(positions[i[0]]);
        const glm::dvec3 e2 = glm::dvec3(positions[i[2]]) - glm::dvec3(positions[i[0]]);
        const glm::dvec3 area = glm::cross(e1, e2);  // weights each face by its area
        for (uint32_t v : i) faceNormal[v] += area;
        if (uvs.empty()) continue;
        const glm::dvec2 d1 = glm::dvec2(uvs[i[1]]) - glm::dvec2(uvs[i[0]]);
        const glm::dvec2 d2 = glm::dvec2(uvs[i[2]]) - glm::dvec2(uvs[i[0]]);
        const double det = d1.x * d2.y - d2.x * d1.y;
        if (!(std::abs(det) > 1e-20) || !std::isfinite(det)) continue;
        // Solve e1 = d1.x dp/du + d1.y dp/dv, e2 likewise; each face weighted by its area.
        const glm::dvec3 u = (e1 * d2.y - e2 * d1.y) / det, vv = (e2 * d1.x - e1 * d2.x) / det;
        const double w = glm::length(area);
        for (uint32_t v : i) {
            dpdu[v] += u * w;
            dpdv[v] += vv * w;
        }
    }
    std::vector<glm::vec4> out(n);
    for (size_t v = 0; v < n; ++v) {
        glm::vec3 normal = normals.empty() ? glm::vec3(0.0f) : normals[v];
        if (!(glm::length(normal) > 0.0f)) {
            const double len = glm::length(faceNormal[v]);
            normal = len > 0.0 ? glm::vec3(faceNormal[v] / len) : glm::vec3(0, 0, 1);
        }
        normal = glm::normalize(normal);
        const glm::vec3 tangent = orthogonalTangent(normal, glm::vec3(dpdu[v]));
        // glTF's bitangent points up the image, towards -v.
        const float handedness = glm::dot(glm::cross(normal, tangent), -glm::vec3(dpdv[v])) < 0.0f ? -1.0f : 1.0f;
        out[v] = glm::vec4(tangent, handedness);
    }
    return out;
}

}  // namespace pf::gltf
