#include "bvh/bvh_wide.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>

#include "common/check.h"

namespace pf {
namespace {

uint32_t offsetOf(const gpu::GpuBvhNode& n) { return gpu::floatToBits(n.boundsMin.w); }
uint32_t countOf(const gpu::GpuBvhNode& n) { return gpu::floatToBits(n.boundsMax.w); }
bool isLeaf(const gpu::GpuBvhNode& n) { return countOf(n) != 0; }

double halfArea(const gpu::GpuBvhNode& n) {
    const glm::dvec3 e = glm::dvec3(glm::vec3(n.boundsMax)) - glm::dvec3(glm::vec3(n.boundsMin));
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

// The children a binary interior node has as a wide node, and the stack entries a
// traversal below it can hold.
struct Collapsed {
    std::array<uint32_t, BVH_WIDTH> children{};  // binary node indices
    int count = 0;
    int need = 0;
};

class Collapser {
public:
    explicit Collapser(const std::vector<gpu::GpuBvhNode>& binary)
        : m_bin(binary), m_collapsed(binary.size()), m_depth(binary.size(), 0) {}

    WideBvh run() {
        WideBvh out;
        if (m_bin.empty()) return out;
        PF_CHECK_LT(m_bin.size(), size_t(BVH_LEAF_BIT) - 1);
        depths();
        // Children come after their parent in the binary array: backwards is bottom-up.
        for (size_t i = m_bin.size(); i-- > 0;)
            if (!isLeaf(m_bin[i])) collapse(static_cast<uint32_t>(i));
        layout(out);
        return out;
    }

private:
    void depths() {
        m_depth[0] = 1;
        for (size_t i = 0; i < m_bin.size(); ++i) {
            if (isLeaf(m_bin[i])) continue;
            const uint32_t c = offsetOf(m_bin[i]);
            m_depth[c] = m_depth[c + 1] = m_depth[i] + 1;
        }
    }

    int needOf(const std::array<uint32_t, BVH_WIDTH>& children, int count) const {
        int below = 0;
        for (int i = 0; i < count; ++i)
            if (!isLeaf(m_bin[children[i]])) below = std::max(below, m_collapsed[children[i]].need);
        return count - 1 + below;
    }

    void collapse(uint32_t x) {
        Collapsed& c = m_collapsed[x];
        const uint32_t first = offsetOf(m_bin[x]);
        c.children[0] = first;
        c.children[1] = first + 1;
        c.count = 2;
        const int budget = BVH_STACK_SIZE - (m_depth[x] - 1);
        while (c.count < BVH_WIDTH) {
            // Interior candidates, largest area first; open the first that fits.
            std::array<int, BVH_WIDTH> order{};
            int candidates = 0;
            for (int i = 0; i < c.count; ++i)
                if (!isLeaf(m_bin[c.children[i]])) order[candidates++] = i;
            std::stable_sort(order.begin(), order.begin() + candidates, [&](int a, int b) {
                return halfArea(m_bin[c.children[a]]) > halfArea(m_bin[c.children[b]]);
            });
            bool opened = false;
            for (int k = 0; k < candidates && !opened; ++k) {
                std::array<uint32_t, BVH_WIDTH> next = c.children;
                const uint32_t grand = offsetOf(m_bin[c.children[order[k]]]);
                next[order[k]] = grand;  // in place, so the slots keep the binary order
                for (int i = c.count; i > order[k] + 1; --i) next[i] = next[i - 1];
                next[order[k] + 1] = grand + 1;
                if (needOf(next, c.count + 1) <= budget) {
                    c.children = next;
                    c.count += 1;
                    opened = true;
                }
            }
            if (!opened) break;
        }
        c.need = needOf(c.children, c.count);
        PF_CHECK_LE(c.need, budget);
    }

    // Quantises the boxes of `boxes[0 .. count)` into `node` (GpuWideBvhNode).
    static void quantise(gpu::GpuWideBvhNode& node, const gpu::GpuBvhNode* const* boxes,
                         int count) {
        glm::vec3 lo(FLT_MAX), hi(-FLT_MAX);
        for (int i = 0; i < count; ++i) {
            lo = glm::min(lo, glm::vec3(boxes[i]->boundsMin));
            hi = glm::max(hi, glm::vec3(boxes[i]->boundsMax));
        }
        uint32_t biased[3];
        for (int a = 0; a < 3; ++a) {
            const double extent = double(hi[a]) - double(lo[a]);
            int e = extent > 0.0 ? int(std::ceil(std::log2(extent / 255.0))) : -126;
            e = std::clamp(e, -126, 127);
            while (e < 127 && std::ldexp(255.0, e) < extent) ++e;
            while (e > -126 && std::ldexp(255.0, e - 1) >= extent) --e;
            // The extent in double may be rounded: check the top plane as decoded.
            while (e < 127 && lo[a] + 255.0f * gpu::bitsToFloat(uint32_t(e + 127) << 23) < hi[a]) ++e;
            biased[a] = uint32_t(e + 127);
        }
        node.origin = glm::vec4(lo, gpu::bitsToFloat(biased[0] | biased[1] << 8 | biased[2] << 16));
        uint32_t* planes[3][2] = {{&node.qxy.x, &node.qxy.y}, {&node.qxy.z, &node.qxy.w},
                                  {&node.qz.x, &node.qz.y}};
        for (int a = 0; a < 3; ++a) {
            const float scale = gpu::bitsToFloat(biased[a] << 23);
            auto decode = [&](int q) { return lo[a] + float(q) * scale; };
            for (int i = 0; i < count; ++i) {
                const float clo = boxes[i]->boundsMin[a], chi = boxes[i]->boundsMax[a];
                int qlo = int(std::clamp(std::floor((double(clo) - lo[a]) / scale), 0.0, 255.0));
                while (qlo > 0 && decode(qlo) > clo) --qlo;
                int qhi = int(std::clamp(std::ceil((double(chi) - lo[a]) / scale), 0.0, 255.0));
                while (qhi < 255 && decode(qhi) < chi) ++qhi;
                PF_CHECK(decode(qlo) <= clo && decode(qhi) >= chi);
                *planes[a][0] |= uint32_t(qlo) << (8 * i);
                *planes[a][1] |= uint32_t(qhi) << (8 * i);
            }
        }
    }

    static gpu::GpuWideBvhNode emptyNode() {
        gpu::GpuWideBvhNode n{};
        n.origin = glm::vec4(0.0f, 0.0f, 0.0f, gpu::bitsToFloat(127u | 127u << 8 | 127u << 16));
        n.qxy = glm::uvec4(0);
        n.qz = glm::uvec4(0);
        n.child = glm::uvec4(BVH_NO_CHILD);
        return n;
    }

    static void setLeaf(gpu::GpuWideBvhNode& node, int slot, const gpu::GpuBvhNode& b) {
        PF_CHECK_LT(offsetOf(b), BVH_LEAF_BIT - 1);
        PF_CHECK_LE(countOf(b), 255u);
        node.child[slot] = BVH_LEAF_BIT | offsetOf(b);
        node.qz.z |= countOf(b) << (8 * slot);
    }

    void layout(WideBvh& out) {
        struct Item {
            uint32_t wide, binary;
            int depth;
        };
        out.nodes.push_back(emptyNode());
        std::vector<Item> stack;
        if (isLeaf(m_bin[0])) {
            // A root leaf: one wide node holding it.
            gpu::GpuWideBvhNode& root = out.nodes[0];
            const gpu::GpuBvhNode* box = &m_bin[0];
            quantise(root, &box, 1);
            setLeaf(root, 0, m_bin[0]);
            out.depth = 1;
            out.stackNeed = 0;
            return;
        }
        out.stackNeed = m_collapsed[0].need;
        stack.push_back({0, 0, 1});
        while (!stack.empty()) {
            const Item item = stack.back();
            stack.pop_back();
            out.depth = std::max(out.depth, item.depth);
            const Collapsed& c = m_collapsed[item.binary];
            // Interior children get consecutive indices; pushed in reverse so that the
            // first is laid out (depth first) right after.
            uint32_t next = static_cast<uint32_t>(out.nodes.size());
            std::array<Item, BVH_WIDTH> pending{};
            int pendingCount = 0;
            gpu::GpuWideBvhNode node = emptyNode();
            const gpu::GpuBvhNode* boxes[BVH_WIDTH];
            for (int i = 0; i < c.count; ++i) boxes[i] = &m_bin[c.children[i]];
            quantise(node, boxes, c.count);
            for (int i = 0; i < c.count; ++i) {
                const gpu::GpuBvhNode& b = m_bin[c.children[i]];
                if (isLeaf(b)) {
                    setLeaf(node, i, b);
                } else {
                    node.child[i] = next;
                    pending[pendingCount++] = {next, c.children[i], item.depth + 1};
                    next += 1;
                }
            }
            out.nodes[item.wide] = node;
            out.nodes.resize(next, emptyNode());
            for (int k = pendingCount; k-- > 0;) stack.push_back(pending[k]);
        }
    }

    const std::vector<gpu::GpuBvhNode>& m_bin;
    std::vector<Collapsed> m_collapsed;
    std::vector<int> m_depth;
};

}  // namespace

WideChildBox decodeChildBox(const gpu::GpuWideBvhNode& n, int slot) {
    const uint32_t e = gpu::floatToBits(n.origin.w);
    const uint32_t planes[3][2] = {{n.qxy.x, n.qxy.y}, {n.qxy.z, n.qxy.w}, {n.qz.x, n.qz.y}};
    WideChildBox box;
    for (int a = 0; a < 3; ++a) {
        const float scale = gpu::bitsToFloat(((e >> (8 * a)) & 0xffu) << 23);
        box.lo[a] = n.origin[a] + float((planes[a][0] >> (8 * slot)) & 0xffu) * scale;
        box.hi[a] = n.origin[a] + float((planes[a][1] >> (8 * slot)) & 0xffu) * scale;
    }
    return box;
}

WideBvh collapseToWide(const std::vector<gpu::GpuBvhNode>& binary) {
    return Collapser(binary).run();
}

}  // namespace pf
