#include "support/bvh/test_trees.h"

#include <algorithm>
#include <cmath>

#include "bvh/bvh_wide.h"

namespace pf::test {

Caterpillar caterpillar(int levels) {
    Caterpillar c;
    auto& nodes = c.bvh.nodes;
    nodes.resize(1);
    std::vector<int> depth{1};
    std::vector<std::pair<uint32_t, int>> leaves;  // (node, level), in slot order
    uint32_t spine = 0;
    for (int j = 0; j < levels; ++j) {
        const uint32_t pair = static_cast<uint32_t>(nodes.size());  // (side, next spine)
        nodes.resize(nodes.size() + 4);
        depth.resize(nodes.size());
        nodes[spine].boundsMin.w = gpu::bitsToFloat(pair);
        nodes[spine].boundsMax.w = gpu::bitsToFloat(0u);
        nodes[pair].boundsMin.w = gpu::bitsToFloat(pair + 2);  // side: two leaves
        nodes[pair].boundsMax.w = gpu::bitsToFloat(0u);
        depth[pair] = depth[pair + 1] = depth[spine] + 1;
        depth[pair + 2] = depth[pair + 3] = depth[spine] + 2;
        leaves.emplace_back(pair + 2, j);
        leaves.emplace_back(pair + 3, j);
        spine = pair + 1;
    }
    leaves.emplace_back(spine, levels);
    const uint32_t n = static_cast<uint32_t>(leaves.size());
    for (uint32_t k = 0; k < n; ++k) {
        const float s = std::ldexp(1.0f, -leaves[k].second);
        const glm::vec3 a(0.5f * s, 0, 0), b(s, k % 2 ? 0.5f * s : s, 0), d(0.5f * s, 0, s);
        c.positions.insert(c.positions.end(), {a, b, d});
        gpu::GpuBvhNode& leaf = nodes[leaves[k].first];
        leaf.boundsMin = glm::vec4(glm::min(a, glm::min(b, d)), gpu::bitsToFloat(k));
        leaf.boundsMax = glm::vec4(glm::max(a, glm::max(b, d)), gpu::bitsToFloat(1u));
        c.bvh.triangleOrder.push_back(k);
    }
    // Interior boxes bottom-up (children follow their parents).
    for (size_t i = nodes.size(); i-- > 0;) {
        if (gpu::floatToBits(nodes[i].boundsMax.w) != 0) continue;
        const uint32_t first = gpu::floatToBits(nodes[i].boundsMin.w);
        const glm::vec3 lo = glm::min(glm::vec3(nodes[first].boundsMin), glm::vec3(nodes[first + 1].boundsMin));
        const glm::vec3 hi = glm::max(glm::vec3(nodes[first].boundsMax), glm::vec3(nodes[first + 1].boundsMax));
        nodes[i].boundsMin = glm::vec4(lo, nodes[i].boundsMin.w);
        nodes[i].boundsMax = glm::vec4(hi, 0.0f);
    }
    c.bvh.depth = *std::max_element(depth.begin(), depth.end());
    c.bvh.leafCount = static_cast<int>(n);
    c.bvh.maxLeafSize = 1;
    c.bvh.wide = collapseToWide(nodes);
    return c;
}

std::vector<RayQuery> caterpillarRays(uint64_t seed) {
    TestRng rng(seed);
    std::vector<RayQuery> rays;
    for (int i = 0; i < 100; ++i)
        rays.push_back({glm::vec3(-1.0f, 0.0f, 0.0f), std::ldexp(rng.uniform(), -int(rng.next() % 60)),
                        glm::vec3(1, 0, 0), 3e38f});
    for (const RayQuery& r : randomRays(500, seed + 1, glm::vec3(-0.1f), glm::vec3(1.1f))) rays.push_back(r);
    return rays;
}

std::string joinedErrors(const std::vector<std::string>& errors) {
    std::string s;
    for (const std::string& e : errors) s += "\n  " + e;
    return s;
}

}  // namespace pf::test
