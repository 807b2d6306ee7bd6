// Reading accessors with every index and byte range checked first: accessor, bufferView
// and buffer indices; element size and stride; count * stride within the view; the
// view within its buffer; index values below the vertex count. A violation is a
// SceneError naming the accessor and what it was read for. Sparse accessors and
// accessors without a bufferView are refused (no exporter we target writes them for
// geometry).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <initializer_list>
#include <string>
#include <vector>

#include "scene/gltf_context.h"

namespace pf::gltf {

// Float VEC3 (POSITION, NORMAL).
std::vector<glm::vec3> readVec3(const Context& ctx, int accessor,
                                const std::string& role);

// TEXCOORD_n: float VEC2, or normalized unsigned byte/short VEC2.
std::vector<glm::vec2> readTexCoords(const Context& ctx, int accessor,
                                     const std::string& role);

// Indices: unsigned byte/short/int SCALAR, each < vertexCount.
std::vector<uint32_t> readIndices(const Context& ctx, int accessor,
                                  const std::string& role, size_t vertexCount);

// Every component of a SCALAR/VEC3/VEC4 accessor (type: TINYGLTF_TYPE_*), flattened,
// as doubles: float as is, integer types (among componentTypes) only when normalized,
// converted as glTF says (signed: max(c / max, -1)). Animation keyframes.
std::vector<double> readComponents(const Context& ctx, int accessor, const std::string& role, int type,
                                   std::initializer_list<int> componentTypes);

// The element count of an accessor (checked index), without reading it.
size_t accessorCount(const Context& ctx, int accessor, const std::string& role);

}  // namespace pf::gltf
