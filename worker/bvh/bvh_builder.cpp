#include "bvh/bvh_builder.h"

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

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
    int bin = 0;         // binned: left holds centroid bins [0, bin); exact: left holds `bin` triangles
    bool exact = false;  // an exact sweep over the sorted centroids of a small node
    double cost = 0.0;
};

// Nodes of at most this many triangles weigh every split between their sorted
// centroids instead of binning: fewer candidates than the bins, no bins to clear, and
// the best split rather than the best bin boundary. Most nodes of a tree are this small.
constexpr uint32_t kExactSahMax = 16;

// The order of the exact sweep: centroid along the axis, then the original index, so
// that it does not depend on the order the range happens to be in.
struct SortKey {
    float c;
    uint32_t index;
    bool operator<(const SortKey& o) const { return c < o.c || (c == o.c && index < o.index); }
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

// What one thread writes while it builds (the top of the tree, or one subtree): its
// nodes, numbered as the serial build would number them from the subtree's root (0),
// its scratch bins, and its share of the statistics.
struct Scratch {
    std::vector<gpu::GpuBvhNode> nodes;
    std::vector<Bin> bins;  // 3 axes x bins, reused by every node
    std::vector<double> rightArea;
    std::vector<uint32_t> rightCount;
    int leafCount = 0, maxLeafSize = 0, depth = 0;
    explicit Scratch(int binCount)
        : bins(size_t(3) * binCount),
          rightArea(std::max<size_t>(binCount, kExactSahMax)),
          rightCount(binCount) {}
};

// A subtree left for the parallel phase: `node` in the top's numbering.
struct Deferred {
    Task task;
    std::unique_ptr<Scratch> scratch;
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
    }

    // Parallel and serial builds give the same tree, node for node: subtrees below
    // `cutoff` triangles are built by worker threads, each on its own range of the
    // primitive array and into its own node array, numbered as the serial build would
    // number them; the assembly replays the serial build's allocation order.
    Bvh run(unsigned threads) {
        Bvh bvh;
        bvh.maxLeafSize = 0;
        if (m_prims.empty()) return bvh;
        const size_t n = m_prims.size();
        const size_t cutoff = threads > 1 && n >= 65536 ? std::max<size_t>(4096, n / (8 * threads)) : SIZE_MAX;
        Scratch top(m_options.bins);
        std::vector<Deferred> deferred;
        std::vector<int32_t> deferredAt;  // per top node: index into deferred, or -1
        buildTree({0, 0, static_cast<uint32_t>(n), 1}, top, cutoff, &deferred, &deferredAt);
        if (!deferred.empty()) {
            // Largest first, so no thread is left with a big one at the end.
            std::vector<size_t> order(deferred.size());
            for (size_t i = 0; i < order.size(); ++i) order[i] = i;
            std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
                return deferred[a].task.end - deferred[a].task.begin > deferred[b].task.end - deferred[b].task.begin;
            });
            std::atomic<size_t> next{0};
            std::exception_ptr failure;
            std::mutex failureLock;
            auto work = [&] {
                for (size_t k; (k = next.fetch_add(1)) < order.size();) {
                    try {
                        Deferred& d = deferred[order[k]];
                        d.scratch = std::make_unique<Scratch>(m_options.bins);
                        Task local = d.task;
                        local.node = 0;
                        buildTree(local, *d.scratch, SIZE_MAX, nullptr, nullptr);
                    } catch (...) {
                        std::lock_guard<std::mutex> lock(failureLock);
                        failure = std::current_exception();
                    }
                }
            };
            std::vector<std::thread> pool;
            for (unsigned t = 1; t < std::min<size_t>(threads, deferred.size()); ++t) pool.emplace_back(work);
            work();
            for (std::thread& t : pool) t.join();
            if (failure) std::rethrow_exception(failure);
        }
        bvh.nodes = assemble(top, deferred, deferredAt);
        for (const Scratch* sc : scratches(top, deferred)) {
            bvh.leafCount += sc->leafCount;
            bvh.maxLeafSize = std::max(bvh.maxLeafSize, sc->maxLeafSize);
            bvh.depth = std::max(bvh.depth, sc->depth);
        }
        bvh.triangleOrder.resize(m_prims.size());
        for (size_t i = 0; i < m_prims.size(); ++i)
            bvh.triangleOrder[i] = m_prims[i].index;
        bvh.wide = collapseToWide(bvh.nodes);
        return bvh;
    }

private:
    // The serial build of the subtree at root.node of sc.nodes (which it creates):
    // children in pairs at the end of sc.nodes, left subtree first. With `deferred`, a
    // node of fewer than `cutoff` triangles is left for the parallel phase.
    void buildTree(const Task& root, Scratch& sc, size_t cutoff, std::vector<Deferred>* deferred,
                   std::vector<int32_t>* deferredAt) {
        sc.nodes.reserve(deferred ? 1024 : 2 * size_t(root.end - root.begin));
        sc.nodes.emplace_back();
        if (deferredAt) deferredAt->push_back(-1);
        std::vector<Task> tasks;
        tasks.reserve(size_t(2) * m_options.maxDepth + 2);
        tasks.push_back(root);
        while (!tasks.empty()) {
            const Task task = tasks.back();
            tasks.pop_back();
            if (deferred && task.end - task.begin < cutoff) {
                (*deferredAt)[task.node] = int32_t(deferred->size());
                deferred->push_back({task, nullptr});
                continue;
            }
            const uint32_t mid = buildNode(task, sc);
            if (mid == 0) continue;  // leaf
            const uint32_t child = static_cast<uint32_t>(sc.nodes.size());
            sc.nodes.resize(sc.nodes.size() + 2);
            if (deferredAt) deferredAt->resize(sc.nodes.size(), -1);
            sc.nodes[task.node].boundsMin.w = gpu::bitsToFloat(child);
            tasks.push_back({child + 1, mid, task.end, task.depth + 1});
            tasks.push_back({child, task.begin, mid, task.depth + 1});
        }
    }

    static std::vector<const Scratch*> scratches(const Scratch& top, const std::vector<Deferred>& deferred) {
        std::vector<const Scratch*> all{&top};
        for (const Deferred& d : deferred) all.push_back(d.scratch.get());
        return all;
    }

    // The nodes in the serial build's numbering: replays its loop (pop a node; an
    // interior one gets the next pair for its children, left popped first) over the
    // top tree and the subtrees the threads built.
    static std::vector<gpu::GpuBvhNode> assemble(const Scratch& top, const std::vector<Deferred>& deferred,
                                                 const std::vector<int32_t>& deferredAt) {
        size_t total = top.nodes.size();
        for (const Deferred& d : deferred) total += d.scratch->nodes.size() - 1;
        std::vector<gpu::GpuBvhNode> out(total);
        struct Ref {
            const Scratch* source;
            uint32_t index, dst;
        };
        std::vector<Ref> stack{{&top, 0, 0}};
        uint32_t size = 1;
        while (!stack.empty()) {
            Ref r = stack.back();
            stack.pop_back();
            if (r.source == &top && deferredAt[r.index] >= 0)
                r = {deferred[deferredAt[r.index]].scratch.get(), 0, r.dst};
            gpu::GpuBvhNode node = r.source->nodes[r.index];
            if (gpu::floatToBits(node.boundsMax.w) == 0) {  // interior: children at child, child + 1
                const uint32_t child = gpu::floatToBits(node.boundsMin.w);
                node.boundsMin.w = gpu::bitsToFloat(size);
                stack.push_back({r.source, child + 1, size + 1});
                stack.push_back({r.source, child, size});
                size += 2;
            }
            out[r.dst] = node;
        }
        PF_CHECK(size == total);
        return out;
    }

    // Writes the node's bounds and, for a leaf, its range; returns the split point of
    // [begin, end) for an interior node, 0 for a leaf.
    uint32_t buildNode(const Task& task, Scratch& sc) {
        Box bounds, centroids;
        for (uint32_t i = task.begin; i < task.end; ++i) {
            const PrimRef& p = m_prims[i];
            bounds.grow(Box{p.lo, p.hi});
            const glm::vec3 c = p.centroid();
            centroids.grow(Box{c, c});
        }
        gpu::GpuBvhNode& node = sc.nodes[task.node];
        node.boundsMin = glm::vec4(bounds.lo, 0.0f);
        node.boundsMax = glm::vec4(bounds.hi, 0.0f);

        const uint32_t count = task.end - task.begin;
        const uint32_t maxLeaf = static_cast<uint32_t>(m_options.maxLeafSize);
        const int levelsLeft = m_options.maxDepth - task.depth + 1;  // this one included
        if (count <= 1 || levelsLeft <= 1) return makeLeaf(task, sc);

        // Keep SAH only while a balanced split into maxLeafSize leaves would still fit
        // under this node with a level to spare (see bvh_builder.h, "Depth").
        const uint64_t leavesNeeded = (count + maxLeaf - 1) / maxLeaf;
        const uint64_t room =
            levelsLeft - 2 >= 62 ? UINT64_MAX : uint64_t(1) << (levelsLeft - 2);
        const bool forceMedian = count > maxLeaf && leavesNeeded > room;

        Split split;
        if (!forceMedian && findSahSplit(task, bounds, centroids, split, sc)) {
            const double leafCost = double(m_options.intersectionCost) * count;
            if (count <= maxLeaf && leafCost <= split.cost) return makeLeaf(task, sc);
            return partitionBySplit(task, centroids, split);
        }
        if (count <= maxLeaf && !forceMedian) return makeLeaf(task, sc);
        return partitionByMedian(task, centroids);
    }

    uint32_t makeLeaf(const Task& task, Scratch& sc) {
        PF_CHECK_LE(task.depth, m_options.maxDepth);
        const uint32_t count = task.end - task.begin;
        sc.nodes[task.node].boundsMin.w = gpu::bitsToFloat(task.begin);
        sc.nodes[task.node].boundsMax.w = gpu::bitsToFloat(count);
        sc.leafCount += 1;
        sc.maxLeafSize = std::max(sc.maxLeafSize, static_cast<int>(count));
        sc.depth = std::max(sc.depth, task.depth);
        return 0;
    }

    Binning binning(const Box& centroids, int axis) const {
        const float extent = centroids.hi[axis] - centroids.lo[axis];
        return {centroids.lo[axis], m_options.bins / double(extent), m_options.bins};
    }

    // The cheapest binned SAH split; false when no axis has a usable centroid extent
    // or the node's area gives SAH nothing to weigh (zero or unbounded).
    bool findSahSplit(const Task& task, const Box& bounds, const Box& centroids,
                      Split& best, Scratch& sc) {
        const double area = bounds.halfArea();
        if (!(area > 0.0) || !std::isfinite(area)) return false;
        if (task.end - task.begin <= kExactSahMax) return exactSahSplit(task, area, best, sc);
        const int bins = m_options.bins;
        bool usable[3];
        Binning binOf[3];
        for (int axis = 0; axis < 3; ++axis) {
            const float extent = centroids.hi[axis] - centroids.lo[axis];
            usable[axis] = extent > 0.0f && std::isfinite(extent);
            if (usable[axis]) binOf[axis] = binning(centroids, axis);
        }
        if (!usable[0] && !usable[1] && !usable[2]) return false;

        std::fill(sc.bins.begin(), sc.bins.end(), Bin{});
        for (uint32_t i = task.begin; i < task.end; ++i) {
            const PrimRef& p = m_prims[i];
            const glm::vec3 c = p.centroid();
            for (int axis = 0; axis < 3; ++axis) {
                if (!usable[axis]) continue;
                Bin& bin = sc.bins[size_t(axis) * bins + binOf[axis].of(c[axis])];
                bin.box.grow(Box{p.lo, p.hi});
                bin.count += 1;
            }
        }

        const double ct = m_options.traversalCost, ci = m_options.intersectionCost;
        best.axis = -1;
        for (int axis = 0; axis < 3; ++axis) {
            if (!usable[axis]) continue;
            const Bin* axisBins = &sc.bins[size_t(axis) * bins];
            // Sweep from the right: area and count of bins [s, bins).
            Box right;
            uint32_t rightCount = 0;
            for (int s = bins - 1; s >= 1; --s) {
                right.grow(axisBins[s].box);
                rightCount += axisBins[s].count;
                sc.rightArea[s] = right.halfArea();
                sc.rightCount[s] = rightCount;
            }
            Box left;
            uint32_t leftCount = 0;
            for (int s = 1; s < bins; ++s) {
                left.grow(axisBins[s - 1].box);
                leftCount += axisBins[s - 1].count;
                if (leftCount == 0 || sc.rightCount[s] == 0) continue;
                const double cost = ct + ci *
                                             (left.halfArea() * leftCount +
                                              sc.rightArea[s] * sc.rightCount[s]) /
                                             area;
                if (best.axis < 0 || cost < best.cost) best = {axis, s, false, cost};
            }
        }
        return best.axis >= 0;
    }

    // Every split of the node's triangles sorted along each axis (SortKey), weighed by
    // SAH; false only when none has triangles on both sides (a single triangle).
    bool exactSahSplit(const Task& task, double area, Split& best, Scratch& sc) const {
        const uint32_t n = task.end - task.begin;
        if (n < 2) return false;
        const double ct = m_options.traversalCost, ci = m_options.intersectionCost;
        const PrimRef* prims = m_prims.data() + task.begin;
        best.axis = -1;
        for (int axis = 0; axis < 3; ++axis) {
            uint32_t order[kExactSahMax];
            SortKey keys[kExactSahMax];
            for (uint32_t i = 0; i < n; ++i) {
                order[i] = i;
                keys[i] = {prims[i].centroid()[axis], prims[i].index};
            }
            std::sort(order, order + n, [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
            Box right;
            for (uint32_t s = n - 1; s >= 1; --s) {
                right.grow(Box{prims[order[s]].lo, prims[order[s]].hi});
                sc.rightArea[s] = right.halfArea();
            }
            Box left;
            for (uint32_t s = 1; s < n; ++s) {
                left.grow(Box{prims[order[s - 1]].lo, prims[order[s - 1]].hi});
                const double cost = ct + ci * (left.halfArea() * s + sc.rightArea[s] * (n - s)) / area;
                // Of equal costs the most even split (identical triangles halve, not peel).
                const bool evener = std::abs(2 * int(s) - int(n)) < std::abs(2 * best.bin - int(n));
                if (best.axis < 0 || cost < best.cost || (cost == best.cost && evener))
                    best = {axis, int(s), true, cost};
            }
        }
        return best.axis >= 0;
    }

    uint32_t partitionBySplit(const Task& task, const Box& centroids,
                              const Split& split) {
        if (split.exact) {
            const int axis = split.axis;
            std::sort(m_prims.begin() + task.begin, m_prims.begin() + task.end,
                      [axis](const PrimRef& a, const PrimRef& b) {
                          return SortKey{a.centroid()[axis], a.index} < SortKey{b.centroid()[axis], b.index};
                      });
            return task.begin + uint32_t(split.bin);
        }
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
    if (o.threads < 0 || o.threads > 1024) fail("threads must be in [0, 1024]");
}

}  // namespace

Bvh buildBvh(std::span<const glm::vec3> positions, const BvhBuildOptions& options) {
    checkOptions(positions.size(), options);
    const unsigned threads = options.threads > 0 ? unsigned(options.threads)
                                                 : std::max(1u, std::thread::hardware_concurrency());
    return Builder(positions, options).run(threads);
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
