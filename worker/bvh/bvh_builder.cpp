#include "bvh/bvh_builder.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace pf {
namespace {

constexpr int kMaxBins = 256;

bool isFinite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

struct Box {
    glm::vec3 lo{FLT_MAX};
    glm::vec3 hi{-FLT_MAX};

    void grow(const Box& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    // In double: a box of 1e30 has an area of 1e60.
    double halfArea() const {
        const glm::dvec3 e = glm::dvec3(hi) - glm::dvec3(lo);
        if (e.x < 0 || e.y < 0 || e.z < 0) return 0.0;
        return e.x * e.y + e.y * e.z + e.z * e.x;
    }
};

// One triangle's box and original index, 32 bytes; the build permutes these in place.
struct PrimRef {
    glm::vec3 lo;
    uint32_t index;
    glm::vec3 hi;
    float unused;

    // Halves first, so that coordinates near FLT_MAX cannot overflow.
    glm::vec3 centroid() const { return 0.5f * lo + 0.5f * hi; }
};

struct Bin {
    Box box;
    uint32_t count = 0;
};

struct Task {
    uint32_t node, begin, end;
    int depth;  // of this node, root = 1
};

struct Split {
    int axis = -1;
    int bin = 0;  // left holds centroid bins [0, bin)
    double cost = 0.0;
};

// Bin index of a centroid coordinate; the same function bins and partitions, so that
// the counts SAH saw are the counts the partition makes.
struct Binning {
    float minimum;
    double scale;  // bins / extent
    int bins;
    int of(float c) const {
        const int k = static_cast<int>(double(c - minimum) * scale);
        return std::min(k, bins - 1);
    }
};

class Builder {
public:
    Builder(std::span<const glm::vec3> positions, const BvhBuildOptions& options)
        : m_options(options) {
        const size_t count = positions.size() / 3;
        m_prims.resize(count);
        for (size_t i = 0; i < count; ++i) {
            const glm::vec3 a = positions[3 * i], b = positions[3 * i + 1],
                            c = positions[3 * i + 2];
            PrimRef& p = m_prims[i];
            p.index = static_cast<uint32_t>(i);
            p.unused = 0.0f;
            const bool finite = isFinite(a) && isFinite(b) && isFinite(c);
            p.lo = finite ? glm::min(a, glm::min(b, c)) : glm::vec3(0.0f);
            p.hi = finite ? glm::max(a, glm::max(b, c)) : glm::vec3(0.0f);
        }
        m_bins.resize(size_t(3) * options.bins);
        m_rightArea.resize(options.bins);
        m_rightCount.resize(options.bins);
    }

    Bvh run() {
        Bvh bvh;
        bvh.maxLeafSize = 0;
        if (m_prims.empty()) return bvh;
        m_nodes.reserve(2 * m_prims.size());
        m_nodes.emplace_back();
        std::vector<Task> tasks;
        tasks.reserve(size_t(2) * m_options.maxDepth + 2);
        tasks.push_back({0, 0, static_cast<uint32_t>(m_prims.size()), 1});
        while (!tasks.empty()) {
            const Task task = tasks.back();
            tasks.pop_back();
            const uint32_t mid = buildNode(task, bvh);
            if (mid == 0) continue;  // leaf
            const uint32_t child = static_cast<uint32_t>(m_nodes.size());
            m_nodes.resize(m_nodes.size() + 2);
            m_nodes[task.node].boundsMin.w = gpu::bitsToFloat(child);
            tasks.push_back({child + 1, mid, task.end, task.depth + 1});
            tasks.push_back({child, task.begin, mid, task.depth + 1});
        }
        bvh.nodes = std::move(m_nodes);
        bvh.triangleOrder.resize(m_prims.size());
        for (size_t i = 0; i < m_prims.size(); ++i)
            bvh.triangleOrder[i] = m_prims[i].index;
        bvh.wide = collapseToWide(bvh.nodes);
        return bvh;
    }

private:
    // Writes the node's bounds and, for a leaf, its range; returns the split point of
    // [begin, end) for an interior node, 0 for a leaf.
    uint32_t buildNode(const Task& task, Bvh& bvh) {
        Box bounds, centroids;
        for (uint32_t i = task.begin; i < task.end; ++i) {
            const PrimRef& p = m_prims[i];
            bounds.grow(Box{p.lo, p.hi});
            const glm::vec3 c = p.centroid();
            centroids.grow(Box{c, c});
        }
        gpu::GpuBvhNode& node = m_nodes[task.node];
        node.boundsMin = glm::vec4(bounds.lo, 0.0f);
        node.boundsMax = glm::vec4(bounds.hi, 0.0f);

        const uint32_t count = task.end - task.begin;
        const uint32_t maxLeaf = static_cast<uint32_t>(m_options.maxLeafSize);
        const int levelsLeft = m_options.maxDepth - task.depth + 1;  // this one included
        if (count <= 1 || levelsLeft <= 1) return makeLeaf(task, bvh);

        // Keep SAH only while a balanced split into maxLeafSize leaves would still fit
        // under this node with a level to spare (see bvh_builder.h, "Depth").
        const uint64_t leavesNeeded = (count + maxLeaf - 1) / maxLeaf;
        const uint64_t room =
            levelsLeft - 2 >= 62 ? UINT64_MAX : uint64_t(1) << (levelsLeft - 2);
        const bool forceMedian = count > maxLeaf && leavesNeeded > room;

        Split split;
        if (!forceMedian && findSahSplit(task, bounds, centroids, split)) {
            const double leafCost = double(m_options.intersectionCost) * count;
            if (count <= maxLeaf && leafCost <= split.cost) return makeLeaf(task, bvh);
            return partitionBySplit(task, centroids, split);
        }
        if (count <= maxLeaf && !forceMedian) return makeLeaf(task, bvh);
        return partitionByMedian(task, centroids);
    }

    uint32_t makeLeaf(const Task& task, Bvh& bvh) {
        PF_CHECK_LE(task.depth, m_options.maxDepth);
        const uint32_t count = task.end - task.begin;
        m_nodes[task.node].boundsMin.w = gpu::bitsToFloat(task.begin);
        m_nodes[task.node].boundsMax.w = gpu::bitsToFloat(count);
        bvh.leafCount += 1;
        bvh.maxLeafSize = std::max(bvh.maxLeafSize, static_cast<int>(count));
        bvh.depth = std::max(bvh.depth, task.depth);
        return 0;
    }

    Binning binning(const Box& centroids, int axis) const {
        const float extent = centroids.hi[axis] - centroids.lo[axis];
        return {centroids.lo[axis], m_options.bins / double(extent), m_options.bins};
    }

    // The cheapest binned SAH split; false when no axis has a usable centroid extent
    // or the node's area gives SAH nothing to weigh (zero or unbounded).
    bool findSahSplit(const Task& task, const Box& bounds, const Box& centroids,
                      Split& best) {
        const double area = bounds.halfArea();
        if (!(area > 0.0) || !std::isfinite(area)) return false;
        const int bins = m_options.bins;
        bool usable[3];
        Binning binOf[3];
        for (int axis = 0; axis < 3; ++axis) {
            const float extent = centroids.hi[axis] - centroids.lo[axis];
            usable[axis] = extent > 0.0f && std::isfinite(extent);
            if (usable[axis]) binOf[axis] = binning(centroids, axis);
        }
        if (!usable[0] && !usable[1] && !usable[2]) return false;

        std::fill(m_bins.begin(), m_bins.end(), Bin{});
        for (uint32_t i = task.begin; i < task.end; ++i) {
            const PrimRef& p = m_prims[i];
            const glm::vec3 c = p.centroid();
            for (int axis = 0; axis < 3; ++axis) {
                if (!usable[axis]) continue;
                Bin& bin = m_bins[size_t(axis) * bins + binOf[axis].of(c[axis])];
                bin.box.grow(Box{p.lo, p.hi});
                bin.count += 1;
            }
        }

        const double ct = m_options.traversalCost, ci = m_options.intersectionCost;
        best.axis = -1;
        for (int axis = 0; axis < 3; ++axis) {
            if (!usable[axis]) continue;
            const Bin* axisBins = &m_bins[size_t(axis) * bins];
            // Sweep from the right: area and count of bins [s, bins).
            Box right;
            uint32_t rightCount = 0;
            for (int s = bins - 1; s >= 1; --s) {
                right.grow(axisBins[s].box);
                rightCount += axisBins[s].count;
                m_rightArea[s] = right.halfArea();
                m_rightCount[s] = rightCount;
            }
            Box left;
            uint32_t leftCount = 0;
            for (int s = 1; s < bins; ++s) {
                left.grow(axisBins[s - 1].box);
                leftCount += axisBins[s - 1].count;
                if (leftCount == 0 || m_rightCount[s] == 0) continue;
                const double cost = ct + ci *
                                             (left.halfArea() * leftCount +
                                              m_rightArea[s] * m_rightCount[s]) /
                                             area;
                if (best.axis < 0 || cost < best.cost) best = {axis, s, cost};
            }
        }
        return best.axis >= 0;
    }

    uint32_t partitionBySplit(const Task& task, const Box& centroids,
                              const Split& split) {
        const Binning binOf = binning(centroids, split.axis);
        const int axis = split.axis;
        auto* first = m_prims.data() + task.begin;
        auto* mid = std::partition(
            first, m_prims.data() + task.end,
            [&](const PrimRef& p) { return binOf.of(p.centroid()[axis]) < split.bin; });
        const uint32_t m = static_cast<uint32_t>(mid - m_prims.data());
        PF_CHECK(m > task.begin && m < task.end);
        return m;
    }

    // Halves by count along the widest centroid axis (any order when all coincide).
    uint32_t partitionByMedian(const Task& task, const Box& centroids) {
        const glm::dvec3 extent = glm::dvec3(centroids.hi) - glm::dvec3(centroids.lo);
        const int axis = extent.x >= extent.y ? (extent.x >= extent.z ? 0 : 2)
                                              : (extent.y >= extent.z ? 1 : 2);
        const uint32_t mid = task.begin + (task.end - task.begin) / 2;
        std::nth_element(m_prims.begin() + task.begin, m_prims.begin() + mid,
                         m_prims.begin() + task.end,
                         [axis](const PrimRef& a, const PrimRef& b) {
                             return a.centroid()[axis] < b.centroid()[axis];
                         });
        return mid;
    }

    BvhBuildOptions m_options;
    std::vector<PrimRef> m_prims;
    std::vector<gpu::GpuBvhNode> m_nodes;
    std::vector<Bin> m_bins;  // 3 axes x bins, reused by every node
    std::vector<double> m_rightArea;
    std::vector<uint32_t> m_rightCount;
};

void checkOptions(size_t positionCount, const BvhBuildOptions& o) {
    auto fail = [](const std::string& what) {
        throw std::invalid_argument("buildBvh(): " + what);
    };
    if (positionCount % 3 != 0) fail("positions must hold 3 vertices per triangle");
    if (positionCount / 3 > (size_t(1) << 31)) fail("more than 2^31 triangles");
    if (o.bins < 2 || o.bins > kMaxBins) fail("bins must be in [2, 256]");
    if (o.maxLeafSize < 1 || o.maxLeafSize > 255) fail("maxLeafSize must be in [1, 255]");
    if (!(o.traversalCost >= 0.0f) || !(o.intersectionCost > 0.0f))
        fail("costs must be finite, traversal >= 0 and intersection > 0");
    if (!std::isfinite(o.traversalCost) || !std::isfinite(o.intersectionCost))
        fail("costs must be finite");
    if (o.maxDepth < 2 || o.maxDepth > BVH_MAX_DEPTH)
        fail("maxDepth must be in [2, BVH_MAX_DEPTH]");
}

}  // namespace

Bvh buildBvh(std::span<const glm::vec3> positions, const BvhBuildOptions& options) {
    checkOptions(positions.size(), options);
    return Builder(positions, options).run();
}

std::vector<bool> leafEnds(const Bvh& bvh) {
    std::vector<bool> last(bvh.triangleOrder.size(), false);
    for (const gpu::GpuBvhNode& n : bvh.nodes) {
        const uint32_t count = gpu::floatToBits(n.boundsMax.w);
        if (count != 0) last[gpu::floatToBits(n.boundsMin.w) + count - 1] = true;
    }
    return last;
}

std::vector<gpu::GpuTriangle> reorderTriangles(std::span<const glm::vec3> positions,
                                               const Bvh& bvh) {
    PF_CHECK_EQ(positions.size(), 3 * bvh.triangleOrder.size());
    std::vector<gpu::GpuTriangle> out(bvh.triangleOrder.size());
    const std::vector<bool> last = leafEnds(bvh);
    for (size_t slot = 0; slot < out.size(); ++slot) {
        const size_t t = 3 * size_t(bvh.triangleOrder[slot]);
        out[slot] = {glm::vec4(positions[t], last[slot] ? 1.0f : 0.0f),
                     glm::vec4(positions[t + 1], 0.0f), glm::vec4(positions[t + 2], 0.0f)};
    }
    return out;
}

}  // namespace pf
