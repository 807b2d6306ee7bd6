// Structural checks of a built BVH, for tests and for debugging a bad build: every
// triangle in exactly one leaf, children inside their parent, leaves around their
// triangles, depth within the cap, and the summary fields of Bvh telling the truth.
#pragma once

#include <glm/glm.hpp>
#include <span>
#include <string>
#include <vector>

#include "bvh/bvh.h"

namespace pf {

// Every broken invariant found, one line each (at most 20); empty when the BVH is
// sound. `positions` are the original triangles, three vertices each; vertices with a
// non-finite coordinate are not checked against boxes.
std::vector<std::string> validateBvh(const Bvh& bvh, std::span<const glm::vec3> positions,
                                     int maxDepth = BVH_MAX_DEPTH);

}  // namespace pf
