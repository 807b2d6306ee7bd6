// Hand-made BVHs for the tests of tests/unit/bvh and tests/gpu/bvh: trees the builder
// would not make, to hold the wide collapse and the traversal to their bounds.
#pragma once

#include <string>
#include <vector>

#include "bvh/bvh.h"
#include "support/bvh/test_meshes.h"

namespace pf::test {

// A caterpillar: spine node j has a pair of leaves (a node of two) on one side and
// the rest of the spine on the other, 58 levels, so the binary tree is at the depth
// cap. Level j lives at scale s = 2^-j, its pair in x in [s/2, s], the rest of the
// spine inside [0, s/2]^3, so the pair's box is the larger and the greedy collapse
// opens it first: full nodes {pair, pair, next pair, spine two levels down} would
// need 3 stack entries every 2 binary levels (87 here); the collapse must hold it to
// BVH_STACK_SIZE. A ray along +x from x = -1 meets the deepest level first, so the
// closest-hit traversal pushes on every level before it gets there.
struct Caterpillar {
    Bvh bvh;              // binary tree by hand, wide tree by collapseToWide()
    Positions positions;  // triangle k in slot k (triangleOrder is the identity)
};
Caterpillar caterpillar(int levels);

// validateBvh()'s errors, one an indented line, for a failure message.
std::string joinedErrors(const std::vector<std::string>& errors);

// Rays along +x from x = -1 on y = z = 0 (the faces all its boxes share), with
// random tmin, then random rays through the box [-0.1, 1.1]^3.
std::vector<RayQuery> caterpillarRays(uint64_t seed);

}  // namespace pf::test
