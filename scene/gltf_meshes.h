// Mesh instances to world-space triangles. Per primitive: triangle lists, strips and
// fans (converted to lists in glTF's vertex order), points and lines skipped; indexed
// or not. Positions by the node's world transform, normals by its inverse transpose;
// a mirroring transform (negative determinant) swaps each triangle's winding so the
// geometric normal stays on the same side of the surface. Triangles with a NaN/Inf
// vertex or zero area are dropped, invalid vertex normals replaced by the geometric
// normal; each kind is counted in Context::repairs and reported once at the end.
// Transforms are in the file's coordinates, in double; the stored floats are relative
// to Scene::origin, which measureInstance's pass over every instance helps choose.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "scene/gltf_context.h"
#include "scene/scene_origin.h"

namespace pf::gltf {

// Appends mesh `mesh` placed by worldFromMesh to ctx.scene; SceneError when the
// triangle budget (LoadOptions::maxTriangles) would be exceeded.
class MeshFlattener {
public:
    explicit MeshFlattener(Context& ctx) : m_ctx(ctx) {}
    // The instance's triangles into `measure`, in the file's coordinates; counts them
    // against the triangle budget, so the pass before the origin is known is bounded too.
    void measureInstance(int mesh, const glm::dmat4& worldFromMesh, GeometryMeasure* measure);
    void appendInstance(int mesh, const glm::dmat4& worldFromMesh);

private:
    // A primitive as triangle-list indices into its vertex arrays, decoded once per
    // mesh and reused by every instance.
    struct Primitive {
        std::vector<glm::vec3> positions;
        std::vector<glm::vec3> normals;   // empty: the mesh has none
        std::vector<glm::vec2> uvs;       // empty: no texture, or the set is missing
        std::vector<glm::vec2> uvs1;      // the material's second set; empty as uvs
        std::vector<glm::vec4> tangents;  // empty: no normal texture (else TANGENT or generated)
        std::vector<uint32_t> triangles;  // 3 per triangle
        uint32_t material = 0;
    };
    const std::vector<Primitive>& decodedMesh(int mesh);
    Primitive decodePrimitive(int mesh, int index);
    void appendPrimitive(const Primitive& p, const glm::dmat4& worldFromMesh);

    void countTriangles(const Primitive& p, size_t* counter) const;

    Context& m_ctx;
    size_t m_measured = 0;  // triangles seen by measureInstance
    std::vector<std::vector<Primitive>> m_meshes;
    std::vector<bool> m_decoded;
};

}  // namespace pf::gltf
