// Vertex tangents for normal maps where a glTF primitive has no TANGENT attribute.
// Lengyel's method (2001): each triangle's dp/du and dp/dv from its uv, summed at the
// vertices it shares, then made orthogonal to the vertex normal. MikkTSpace (which
// Blender writes into TANGENT) computes the same frame on meshes whose uv charts are
// not mirrored across a vertex; where they are, MikkTSpace splits the vertex by
// handedness and this average does not.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace pf::gltf {

// One tangent per vertex: xyz unit, the direction of +u in the surface; w = +-1 so that
// w cross(normal, xyz) points up the image (towards -v, glTF's uv origin being the top
// left), as glTF's TANGENT. `normals` may be empty (the faces' normals are used);
// a vertex whose triangles have no uv gradient gets any unit vector orthogonal to its
// normal. `triangles`: 3 vertex indices a triangle.
std::vector<glm::vec4> generateTangents(const std::vector<glm::vec3>& positions,
                                        const std::vector<glm::vec3>& normals,
                                        const std::vector<glm::vec2>& uvs,
                                        const std::vector<uint32_t>& triangles);

// The vector t made orthogonal to the unit normal n and normalised; any unit vector
// orthogonal to n when t has no part orthogonal to it.
glm::vec3 orthogonalTangent(glm::vec3 n, glm::vec3 t);

}  // namespace pf::gltf
