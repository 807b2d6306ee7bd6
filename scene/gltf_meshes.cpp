#include "scene/gltf_meshes.h"

#include <array>
#include <cmath>

#include "common/error.h"
#include "scene/gltf_accessors.h"
#include "scene/gltf_tangents.h"

namespace pf::gltf {
namespace {

// sin^2 of the smallest angle we keep: a triangle whose edges e1, e2 satisfy
// |e1 x e2|^2 <= kMinSinSquared |e1|^2 |e2|^2 has no usable area or normal, at any scale.
constexpr double kMinSinSquared = 1e-12;

int attribute(const tinygltf::Primitive& p, const std::string& name) {
    auto it = p.attributes.find(name);
    return it == p.attributes.end() ? -1 : it->second;
}

// Triangle-list indices from a primitive's vertex order (glTF 2.0, section 3.7.2.1).
std::vector<uint32_t> triangleList(int mode, const std::vector<uint32_t>& v) {
    std::vector<uint32_t> out;
    const size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        out.assign(v.begin(), v.begin() + std::ptrdiff_t(n - n % 3));
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 0; i + 2 < n; ++i) {
            const size_t odd = i % 2;
            out.insert(out.end(), {v[i], v[i + 1 + odd], v[i + 2 - odd]});
        }
    } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        for (size_t i = 0; i + 2 < n; ++i)
            out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
    }
    return out;
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A mesh-space tangent (xyz, handedness w) in world space: xyz by the linear part of
// the transform (tangents lie in the surface), the bitangent w cross(n, t) by it too,
// and the handedness again from the world-space frame, so that a mirroring transform
// keeps the bitangent where the mesh had it. worldNormal is the vertex's unit normal.
glm::vec4 worldTangent(glm::vec4 tangent, glm::dvec3 meshNormal, const glm::dmat3& linear,
                       glm::vec3 worldNormal) {
    const glm::dvec3 t(tangent);
    const glm::dvec3 bitangent = linear * (double(tangent.w) * glm::cross(meshNormal, t));
    const glm::vec3 world = gltf::orthogonalTangent(worldNormal, glm::vec3(linear * t));
    const bool flipped = glm::dot(glm::cross(glm::dvec3(worldNormal), glm::dvec3(world)), bitangent) < 0.0;
    return glm::vec4(world, flipped ? -1.0f : 1.0f);
}

}  // namespace

MeshFlattener::Primitive MeshFlattener::decodePrimitive(int meshIndex, int index) {
    const tinygltf::Mesh& mesh = m_ctx.model.meshes[size_t(meshIndex)];
    const tinygltf::Primitive& p = mesh.primitives[size_t(index)];
    const std::string where =
        named("mesh", meshIndex, mesh.name) + " primitive " + std::to_string(index);
    Primitive out;

    if (p.material < 0) {
        out.material = m_ctx.defaultMaterial;
        ++m_ctx.repairs.primitivesWithoutMaterial;
    } else if (size_t(p.material) >= m_ctx.model.materials.size()) {
        throw SceneError("GltfLoader::decodePrimitive(): " + where + ": material " +
                         std::to_string(p.material) + " out of range (the file has " +
                         std::to_string(m_ctx.model.materials.size()) + " materials)");
    } else {
        out.material = uint32_t(p.material);
    }
    if (!p.targets.empty()) ++m_ctx.repairs.morphTargetPrimitives;
    if (attribute(p, "COLOR_0") >= 0) ++m_ctx.repairs.vertexColorPrimitives;

    const int position = attribute(p, "POSITION");
    if (position < 0) {
        ++m_ctx.repairs.primitivesWithoutPosition;
        return out;
    }
    out.positions = readVec3(m_ctx, position, "POSITION of " + where);
    const size_t n = out.positions.size();
    if (int normal = attribute(p, "NORMAL"); normal >= 0) {
        out.normals = readVec3(m_ctx, normal, "NORMAL of " + where);
        if (out.normals.size() != n) {
            throw SceneError("GltfLoader::decodePrimitive(): " + where + ": NORMAL has " +
                             std::to_string(out.normals.size()) + " elements, POSITION " +
                             std::to_string(n));
        }
    }
    // The uv sets the material's textures read (gltf_context.h: uvSets).
    const std::array<int, 2> sets =
        out.material < m_ctx.uvSets.size() ? m_ctx.uvSets[out.material] : std::array<int, 2>{-1, -1};
    std::vector<glm::vec2>* slots[2] = {&out.uvs, &out.uvs1};
    for (size_t slot = 0; slot < 2; ++slot) {
        if (sets[slot] < 0) continue;
        const std::string name = "TEXCOORD_" + std::to_string(sets[slot]);
        if (int uv = attribute(p, name); uv >= 0) {
            *slots[slot] = readTexCoords(m_ctx, uv, name + " of " + where);
            if (slots[slot]->size() != n) {
                throw SceneError("GltfLoader::decodePrimitive(): " + where + ": " + name + " has " +
                                 std::to_string(slots[slot]->size()) + " elements, POSITION " + std::to_string(n));
            }
        } else {
            ++m_ctx.repairs.primitivesMissingTexCoord;
        }
    }
    std::vector<uint32_t> order;
    if (p.indices >= 0) {
        order = readIndices(m_ctx, p.indices, "indices of " + where, n);
    } else {
        order.resize(n);
        for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
    }
    out.triangles = triangleList(p.mode, order);
    const bool normalMapped = out.material < m_ctx.scene.materials.size() &&
                              m_ctx.scene.materials[out.material].normalTexture >= 0;
    if (normalMapped) {
        if (int tangent = attribute(p, "TANGENT"); tangent >= 0) {
            const std::vector<double> c = readComponents(m_ctx, tangent, "TANGENT of " + where,
                                                         TINYGLTF_TYPE_VEC4, {TINYGLTF_COMPONENT_TYPE_FLOAT});
            if (c.size() != 4 * n) {
                throw SceneError("GltfLoader::decodePrimitive(): " + where + ": TANGENT has " +
                                 std::to_string(c.size() / 4) + " elements, POSITION " + std::to_string(n));
            }
            out.tangents.resize(n);
            for (size_t i = 0; i < n; ++i)
                out.tangents[i] = glm::vec4(float(c[4 * i]), float(c[4 * i + 1]), float(c[4 * i + 2]),
                                            c[4 * i + 3] < 0.0 ? -1.0f : 1.0f);
        } else {
            // From the uvs the normal texture reads.
            const Texture& normalTexture =
                m_ctx.scene.textures[size_t(m_ctx.scene.materials[out.material].normalTexture)];
            out.tangents = generateTangents(out.positions, out.normals,
                                            normalTexture.secondUvSet ? out.uvs1 : out.uvs, out.triangles);
        }
    }
    return out;
}

const std::vector<MeshFlattener::Primitive>& MeshFlattener::decodedMesh(int mesh) {
    if (mesh < 0 || size_t(mesh) >= m_ctx.model.meshes.size()) {
        throw SceneError("GltfLoader::decodePrimitive(): mesh " + std::to_string(mesh) +
                         " out of range (the file has " +
                         std::to_string(m_ctx.model.meshes.size()) + " meshes)");
    }
    if (m_meshes.empty()) {
        m_meshes.resize(m_ctx.model.meshes.size());
        m_decoded.assign(m_ctx.model.meshes.size(), false);
    }
    if (!m_decoded[size_t(mesh)]) {
        const auto& primitives = m_ctx.model.meshes[size_t(mesh)].primitives;
        for (size_t i = 0; i < primitives.size(); ++i) {
            const int mode = primitives[i].mode;
            if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
                ++m_ctx.repairs.pointOrLinePrimitives;
            } else if (mode < TINYGLTF_MODE_TRIANGLES ||
                       mode > TINYGLTF_MODE_TRIANGLE_FAN) {
                ++m_ctx.repairs.unknownModePrimitives;
            } else {
                m_meshes[size_t(mesh)].push_back(decodePrimitive(mesh, int(i)));
            }
        }
        m_decoded[size_t(mesh)] = true;
    }
    return m_meshes[size_t(mesh)];
}

void MeshFlattener::countTriangles(const Primitive& p, size_t* counter) const {
    *counter += p.triangles.size() / 3;
    if (*counter > m_ctx.options.maxTriangles) {
        throw SceneError("GltfLoader::appendInstance(): the scene has more than " +
                         std::to_string(m_ctx.options.maxTriangles) +
                         " triangles (LoadOptions::maxTriangles)");
    }
}

void MeshFlattener::measureInstance(int mesh, const glm::dmat4& worldFromMesh, GeometryMeasure* measure) {
    for (const Primitive& p : decodedMesh(mesh)) {
        countTriangles(p, &m_measured);
        for (size_t t = 0; t + 2 < p.triangles.size(); t += 3) {
            glm::dvec3 v[3];
            for (int k = 0; k < 3; ++k)
                v[k] = glm::dvec3(worldFromMesh * glm::dvec4(glm::dvec3(p.positions[p.triangles[t + k]]), 1.0));
            measure->addTriangle(v[0], v[1], v[2]);
        }
    }
}

void MeshFlattener::appendInstance(int mesh, const glm::dmat4& worldFromMesh) {
    for (const Primitive& p : decodedMesh(mesh)) {
        countTriangles(p, &m_ctx.trianglesBeforeDrops);
        appendPrimitive(p, worldFromMesh);
    }
}

void MeshFlattener::appendPrimitive(const Primitive& p, const glm::dmat4& worldFromMesh) {
    Scene& scene = m_ctx.scene;
    const glm::dmat3 linear(worldFromMesh);
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
    const bool mirrored = glm::determinant(linear) < 0.0;
    const bool hasNormals = !p.normals.empty();
    // Tangents for every triangle once any has them, zero where no normal map reads them.
    const bool hasTangents = !p.tangents.empty();
    if (hasTangents && scene.tangents.size() < scene.normals.size())
        scene.tangents.resize(scene.normals.size(), glm::vec4(0.0f));
    // A second uv set likewise, zero where no texture reads one.
    if (!p.uvs1.empty() && scene.uvs1.size() < scene.normals.size()) scene.uvs1.resize(scene.normals.size());

    for (size_t t = 0; t + 2 < p.triangles.size(); t += 3) {
        uint32_t idx[3] = {p.triangles[t], p.triangles[t + 1], p.triangles[t + 2]};
        if (mirrored) std::swap(idx[1], idx[2]);
        // In the file's coordinates in double, then to float relative to the origin.
        glm::dvec3 inFile[3];
        glm::vec3 pos[3];
        for (int k = 0; k < 3; ++k) {
            inFile[k] = glm::dvec3(worldFromMesh * glm::dvec4(glm::dvec3(p.positions[idx[k]]), 1.0));
            pos[k] = glm::vec3(inFile[k] - scene.origin);
        }
        if (!finite(pos[0]) || !finite(pos[1]) || !finite(pos[2])) {
            ++m_ctx.repairs.nonFiniteTriangles;
            continue;
        }
        // On the stored floats, in double, so the renderer sees exactly what was tested.
        const glm::dvec3 e1 = glm::dvec3(pos[1]) - glm::dvec3(pos[0]);
        const glm::dvec3 e2 = glm::dvec3(pos[2]) - glm::dvec3(pos[0]);
        const glm::dvec3 cross = glm::cross(e1, e2);
        const double area2 = glm::dot(cross, cross);
        if (!(area2 > kMinSinSquared * glm::dot(e1, e1) * glm::dot(e2, e2)) ||
            !std::isfinite(area2)) {
            ++m_ctx.repairs.zeroAreaTriangles;
            continue;
        }
        const glm::vec3 geometric(cross / std::sqrt(area2));
        // The mesh's face normal (in its own winding), for tangent frames where it has
        // no vertex normals.
        const glm::dvec3 meshFace =
            glm::cross(glm::dvec3(p.positions[p.triangles[t + 1]] - p.positions[p.triangles[t]]),
                       glm::dvec3(p.positions[p.triangles[t + 2]] - p.positions[p.triangles[t]]));
        for (int k = 0; k < 3; ++k) {
            glm::vec3 n = geometric;
            if (hasNormals) {
                const glm::dvec3 shading = normalMatrix * glm::dvec3(p.normals[idx[k]]);
                const double length = glm::length(shading);
                if (length > 1e-20 && std::isfinite(length)) {
                    n = glm::vec3(shading / length);
                } else {
                    ++m_ctx.repairs.invalidNormals;
                }
            }
            scene.positions.push_back(pos[k]);
            scene.normals.push_back(n);
            scene.uvs.push_back(p.uvs.empty() ? glm::vec2(0.0f) : p.uvs[idx[k]]);
            if (!p.uvs1.empty()) {
                scene.uvs1.push_back(p.uvs1[idx[k]]);
            } else if (!scene.uvs1.empty()) {
                scene.uvs1.emplace_back(0.0f);
            }
            if (hasTangents) {
                scene.tangents.push_back(worldTangent(p.tangents[idx[k]],
                                                      hasNormals ? glm::dvec3(p.normals[idx[k]]) : meshFace,
                                                      linear, n));
            } else if (!scene.tangents.empty()) {
                scene.tangents.emplace_back(0.0f);
            }
            scene.bounds.extend(pos[k]);
            scene.fileBounds.extend(inFile[k]);
        }
        scene.materialIndex.push_back(p.material);
        scene.hasVertexNormals.push_back(hasNormals ? 1 : 0);
    }
}

}  // namespace pf::gltf
