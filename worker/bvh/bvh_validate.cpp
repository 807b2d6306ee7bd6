#include "bvh/bvh_validate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pf {
namespace {

constexpr size_t kMaxErrors = 20;

bool isFinite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool inside(glm::vec3 lo, glm::vec3 hi, glm::vec3 p) {
    return glm::all(glm::lessThanEqual(lo, p)) && glm::all(glm::lessThanEqual(p, hi));
}

class Validator {
public:
    Validator(const Bvh& bvh, std::span<const glm::vec3> positions, int maxDepth)
        : m_bvh(bvh), m_positions(positions), m_maxDepth(maxDepth) {}

    std::vector<std::string> run() {
        const size_t count = m_positions.size() / 3;
        if (m_positions.size() % 3 != 0) error("positions not a multiple of 3");
        checkOrder(count);
        if (count == 0) {
            if (!m_bvh.nodes.empty())
                error("empty input but ", m_bvh.nodes.size(), " nodes");
            if (!m_bvh.wide.nodes.empty())
                error("empty input but ", m_bvh.wide.nodes.size(), " wide nodes");
            return m_errors;
        }
        if (m_bvh.nodes.empty()) {
            error("no nodes for ", count, " triangles");
            return m_errors;
        }
        checkTree(count);
        checkWide(count);
        return m_errors;
    }

private:
    template <typename... Parts>
    void error(const Parts&... parts) {
        if (m_errors.size() >= kMaxErrors) return;
        std::ostringstream s;
        (s << ... << parts);
        m_errors.push_back(s.str());
    }

    void checkOrder(size_t count) {
        if (m_bvh.triangleOrder.size() != count) {
            error("triangleOrder has ", m_bvh.triangleOrder.size(), " entries for ",
                  count, " triangles");
            return;
        }
        std::vector<bool> seen(count, false);
        for (size_t slot = 0; slot < count; ++slot) {
            const uint32_t t = m_bvh.triangleOrder[slot];
            if (t >= count || seen[t]) {
                error("triangleOrder[", slot, "] = ", t, " is out of range or repeated");
                continue;
            }
            seen[t] = true;
        }
    }

    struct Visit {
        uint32_t node;
        int depth;
    };

    void checkTree(size_t count) {
        const auto& nodes = m_bvh.nodes;
        std::vector<bool> visited(nodes.size(), false);
        std::vector<int> slotUses(count, 0);
        std::vector<Visit> stack{{0, 1}};
        int depth = 0, leaves = 0, maxLeaf = 0;
        while (!stack.empty() && m_errors.size() < kMaxErrors) {
            const Visit v = stack.back();
            stack.pop_back();
            if (visited[v.node]) {
                error("node ", v.node, " reached twice");
                continue;
            }
            visited[v.node] = true;
            const gpu::GpuBvhNode& n = nodes[v.node];
            const glm::vec3 lo(n.boundsMin), hi(n.boundsMax);
            const uint32_t offset = gpu::floatToBits(n.boundsMin.w);
            const uint32_t leafCount = gpu::floatToBits(n.boundsMax.w);
            if (!isFinite(lo) || !isFinite(hi) || !glm::all(glm::lessThanEqual(lo, hi)))
                error("node ", v.node, " has a non-finite or inverted box");
            if (v.depth > m_maxDepth) error("node ", v.node, " at depth ", v.depth);
            if (leafCount == 0) {
                if (size_t(offset) + 1 >= nodes.size() || offset == 0) {
                    error("node ", v.node, " has children ", offset, " out of range");
                    continue;
                }
                for (uint32_t child = offset; child <= offset + 1; ++child) {
                    const glm::vec3 clo(nodes[child].boundsMin),
                        chi(nodes[child].boundsMax);
                    if (!inside(lo, hi, clo) || !inside(lo, hi, chi))
                        error("child ", child, " pokes out of node ", v.node);
                    stack.push_back({child, v.depth + 1});
                }
                continue;
            }
            leaves += 1;
            maxLeaf = std::max(maxLeaf, static_cast<int>(leafCount));
            depth = std::max(depth, v.depth);
            if (size_t(offset) + leafCount > count) {
                error("leaf ", v.node, " range [", offset, ", ", offset + leafCount,
                      ") beyond ", count, " triangles");
                continue;
            }
            for (uint32_t slot = offset; slot < offset + leafCount; ++slot) {
                slotUses[slot] += 1;
                if (slot >= m_bvh.triangleOrder.size()) continue;
                const size_t t = m_bvh.triangleOrder[slot];
                if (3 * t + 2 >= m_positions.size()) continue;
                const glm::vec3* tri = &m_positions[3 * t];
                // A triangle with a non-finite vertex has a placeholder box instead.
                if (!isFinite(tri[0]) || !isFinite(tri[1]) || !isFinite(tri[2])) continue;
                if (!inside(lo, hi, tri[0]) || !inside(lo, hi, tri[1]) ||
                    !inside(lo, hi, tri[2]))
                    error("leaf ", v.node, " does not contain triangle ", t);
            }
        }
        for (size_t slot = 0; slot < count; ++slot)
            if (slotUses[slot] != 1)
                error("slot ", slot, " is in ", slotUses[slot], " leaves");
        for (size_t i = 0; i < nodes.size(); ++i)
            if (!visited[i]) {
                error("node ", i, " is unreachable");
            }
        if (depth != m_bvh.depth) error("depth is ", depth, ", Bvh says ", m_bvh.depth);
        if (leaves != m_bvh.leafCount)
            error("leafCount is ", leaves, ", Bvh says ", m_bvh.leafCount);
        if (maxLeaf != m_bvh.maxLeafSize)
            error("maxLeafSize is ", maxLeaf, ", Bvh says ", m_bvh.maxLeafSize);
    }

    // The 4-wide tree: every node reached once from the root, children packed first
    // in their slots, every decoded child box around all the triangles below it,
    // every triangle slot in one leaf, and depth and stack need as WideBvh says.
    void checkWide(size_t count) {
        const auto& nodes = m_bvh.wide.nodes;
        if (nodes.empty()) {
            error("no wide nodes for ", count, " triangles");
            return;
        }
        // Bounds of what lies below each node (children follow their parents).
        std::vector<glm::vec3> belowLo(nodes.size(), glm::vec3(INFINITY)),
            belowHi(nodes.size(), glm::vec3(-INFINITY));
        for (size_t w = nodes.size(); w-- > 0;)
            for (int i = 0; i < BVH_WIDTH; ++i) {
                const uint32_t ref = nodes[w].child[i];
                if (ref == BVH_NO_CHILD) continue;
                glm::vec3 lo, hi;
                if (isWideLeaf(ref)) {
                    leafBounds(wideLeafFirst(ref), wideLeafCount(nodes[w], i), count, lo, hi);
                } else if (ref > w && ref < nodes.size()) {
                    lo = belowLo[ref];
                    hi = belowHi[ref];
                } else {
                    continue;  // reported below
                }
                belowLo[w] = glm::min(belowLo[w], lo);
                belowHi[w] = glm::max(belowHi[w], hi);
            }
        std::vector<int> reached(nodes.size(), 0), depthOf(nodes.size(), 0);
        std::vector<int> slotUses(count, 0);
        std::vector<uint32_t> stack{0};
        depthOf[0] = 1;
        int depth = 0;
        while (!stack.empty() && m_errors.size() < kMaxErrors) {
            const uint32_t w = stack.back();
            stack.pop_back();
            if (reached[w]++ > 0) {
                error("wide node ", w, " reached twice");
                continue;
            }
            depth = std::max(depth, depthOf[w]);
            const gpu::GpuWideBvhNode& n = nodes[w];
            int children = 0;
            for (int i = 0; i < BVH_WIDTH; ++i) {
                const uint32_t ref = n.child[i];
                if (ref == BVH_NO_CHILD) {
                    if (wideLeafCount(n, i) != 0) error("wide node ", w, " slot ", i, ": count on an empty slot");
                    continue;
                }
                if (children != i) error("wide node ", w, " slot ", i, " follows an empty slot");
                children += 1;
                const WideChildBox box = decodeChildBox(n, i);
                if (!isFinite(box.lo) || !isFinite(box.hi) || !glm::all(glm::lessThanEqual(box.lo, box.hi)))
                    error("wide node ", w, " slot ", i, " has a non-finite or inverted box");
                if (isWideLeaf(ref)) {
                    const uint32_t first = wideLeafFirst(ref), leafCount = wideLeafCount(n, i);
                    if (leafCount == 0 || size_t(first) + leafCount > count) {
                        error("wide node ", w, " slot ", i, ": leaf [", first, ", +", leafCount,
                              ") beyond ", count, " triangles");
                        continue;
                    }
                    for (uint32_t slot = first; slot < first + leafCount; ++slot) slotUses[slot] += 1;
                    glm::vec3 lo, hi;
                    leafBounds(first, leafCount, count, lo, hi);
                    if (!inside(box.lo, box.hi, lo) || !inside(box.lo, box.hi, hi))
                        error("wide node ", w, " slot ", i, ": decoded box misses its leaf's triangles");
                    continue;
                }
                if (wideLeafCount(n, i) != 0) error("wide node ", w, " slot ", i, ": count on a node");
                if (ref <= w || ref >= nodes.size()) {
                    error("wide node ", w, " slot ", i, " points to ", ref, ", out of range or before it");
                    continue;
                }
                if (!inside(box.lo, box.hi, belowLo[ref]) || !inside(box.lo, box.hi, belowHi[ref]))
                    error("wide node ", w, " slot ", i, ": decoded box misses what lies below it");
                depthOf[ref] = depthOf[w] + 1;
                stack.push_back(ref);
            }
            if (children < (w == 0 ? 1 : 2)) error("wide node ", w, " has ", children, " children");
        }
        for (size_t i = 0; i < nodes.size(); ++i)
            if (!reached[i]) error("wide node ", i, " is unreachable");
        for (size_t slot = 0; slot < count; ++slot)
            if (slotUses[slot] != 1) error("slot ", slot, " is in ", slotUses[slot], " wide leaves");
        if (depth != m_bvh.wide.depth) error("wide depth is ", depth, ", WideBvh says ", m_bvh.wide.depth);
        // need(node) = children - 1 + max need of interior children.
        std::vector<int> need(nodes.size(), 0);
        for (size_t w = nodes.size(); w-- > 0;) {
            int children = 0, deeper = 0;
            for (int i = 0; i < BVH_WIDTH; ++i) {
                const uint32_t ref = nodes[w].child[i];
                if (ref == BVH_NO_CHILD) continue;
                children += 1;
                if (!isWideLeaf(ref) && ref > w && ref < nodes.size()) deeper = std::max(deeper, need[ref]);
            }
            need[w] = std::max(0, children - 1) + deeper;
        }
        if (need[0] != m_bvh.wide.stackNeed)
            error("wide stack need is ", need[0], ", WideBvh says ", m_bvh.wide.stackNeed);
        if (need[0] > BVH_STACK_SIZE) error("wide stack need ", need[0], " > BVH_STACK_SIZE");
    }

    // Bounds of a leaf's triangles as the builder boxed them (a point at the origin
    // for a triangle with a non-finite vertex); empty (inverted) for a bad range.
    void leafBounds(uint32_t first, uint32_t leafCount, size_t count, glm::vec3& lo,
                    glm::vec3& hi) const {
        lo = glm::vec3(INFINITY);
        hi = glm::vec3(-INFINITY);
        for (uint32_t slot = first; slot < first + leafCount && slot < count; ++slot) {
            if (slot >= m_bvh.triangleOrder.size()) continue;
            const size_t t = m_bvh.triangleOrder[slot];
            if (3 * t + 2 >= m_positions.size()) continue;
            const glm::vec3* tri = &m_positions[3 * t];
            const bool finite = isFinite(tri[0]) && isFinite(tri[1]) && isFinite(tri[2]);
            for (int v = 0; v < 3; ++v) {
                lo = glm::min(lo, finite ? tri[v] : glm::vec3(0.0f));
                hi = glm::max(hi, finite ? tri[v] : glm::vec3(0.0f));
            }
        }
    }

    const Bvh& m_bvh;
    std::span<const glm::vec3> m_positions;
    int m_maxDepth;
    std::vector<std::string> m_errors;
};

}  // namespace

std::vector<std::string> validateBvh(const Bvh& bvh, std::span<const glm::vec3> positions,
                                     int maxDepth) {
    return Validator(bvh, positions, maxDepth).run();
}

}  // namespace pf
