#include "render/sppm_cell_size.h"

#include <cmath>
#include <limits>

namespace pf {

float SppmRadiusBins::radius(int bin) const { return limit * std::exp2(-(float(bin) + 0.5f) / 4.0f); }

float sppmMedianRadius(const SppmRadiusBins& bins) {
    uint64_t total = 0;
    for (uint32_t c : bins.counts) total += c;
    if (total == 0) return 0;
    uint64_t below = 0;
    int median = 0;
    for (; median < int(bins.counts.size()) - 1; ++median) {
        below += bins.counts[median];
        if (2 * below >= total) break;
    }
    return bins.radius(median);
}

float sppmCellSize(const SppmRadiusBins& bins, uint32_t k, uint32_t maxCells, uint32_t maxExamined) {
    constexpr double kPi = 3.14159265358979;
    int first = -1, last = -1;
    for (int b = 0; b < int(bins.counts.size()); ++b)
        if (bins.counts[b] > 0) {
            if (first < 0) first = b;
            last = b;
        }
    if (first < 0) return 0;
    // Candidates: from four of the largest radii down to a quarter of the smallest, in
    // the histogram's own steps (2^(1/4)). The best truncates the fewest queries (a
    // truncated search is biased), then does the least work.
    const double largest = bins.radius(first), smallest = bins.radius(last);
    double bestWork = std::numeric_limits<double>::infinity(), bestCell = 2 * largest;
    uint64_t bestTruncated = std::numeric_limits<uint64_t>::max();
    for (double c = 4 * largest; c >= 0.25 * smallest; c *= std::exp2(-0.25)) {
        double work = 0;
        uint64_t truncated = 0;
        for (int b = first; b <= last; ++b) {
            if (bins.counts[b] == 0) continue;
            const double R = bins.radius(b);
            const double cells = std::pow(2 * R / c + 2, 3);
            const double photons = double(k) / kPi * std::pow(2 + c / R, 2);
            if (cells > maxCells || photons > maxExamined) truncated += bins.counts[b];
            work += bins.counts[b] * (std::min<double>(cells, maxCells) + std::min<double>(photons, maxExamined));
        }
        if (truncated < bestTruncated || (truncated == bestTruncated && work < bestWork)) {
            bestTruncated = truncated;
            bestWork = work;
            bestCell = c;
        }
    }
    return float(bestCell);
}

}  // namespace pf
