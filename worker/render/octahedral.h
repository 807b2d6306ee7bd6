// Unit vectors in 32 bits, the octahedral map in two snorm16 (the GLSL decoder and
// its references are lib/octahedral.glsl). The encoder tries the four snorm16 points
// around the projection and keeps the one whose decoded direction is nearest (Cigolle
// et al. 2014, "precise" variant), which halves the worst error of plain rounding.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

namespace pf {

// The direction a packed normal decodes to, as lib/octahedral.glsl computes it.
glm::vec3 octahedralDecode(uint32_t packed);

// A zero or non-finite vector encodes +z.
uint32_t octahedralEncode(glm::vec3 n);

}  // namespace pf
