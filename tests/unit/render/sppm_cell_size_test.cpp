// SPPM's grid cell size: the size of least estimated work over the radius histogram
// (render/sppm_cell_size.h), checked on the cases that motivated it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render/sppm_cell_size.h"

namespace pf {
namespace {

constexpr uint32_t kK = 32, kMaxCells = 16384, kMaxExamined = 16384;
constexpr int kBins = 48;

// Bin of radius R for a histogram of limit 1 (as estimate.comp files it).
int binOf(float R) { return int(std::floor(-4.0f * std::log2(R))); }

// The estimated work of one query of radius R in cells of size c (the header's model).
double work(double R, double c) {
    return std::pow(2 * R / c + 2, 3) + kK / 3.14159265358979 * std::pow(2 + c / R, 2);
}

}  // namespace

TEST(SppmCellSize, EmptyHistogramGivesNothing) {
    std::vector<uint32_t> h(kBins, 0);
    EXPECT_EQ(sppmCellSize({h, 1.0f}, kK, kMaxCells, kMaxExamined), 0.0f);
    EXPECT_EQ(sppmMedianRadius({h, 1.0f}), 0.0f);
}

// One radius everywhere: cells about one to two radii wide, as the old rule chose.
TEST(SppmCellSize, OneRadiusGivesCellsOfAboutThatRadius) {
    std::vector<uint32_t> h(kBins, 0);
    h[binOf(0.1f)] = 1000;
    const SppmRadiusBins bins{h, 1.0f};
    const float R = bins.radius(binOf(0.1f));
    const float c = sppmCellSize(bins, kK, kMaxCells, kMaxExamined);
    EXPECT_GE(c, 0.7f * R);
    EXPECT_LE(c, 2.5f * R);
    EXPECT_NEAR(sppmMedianRadius(bins), R, 1e-6f);
}

// A caustic's dense core (small radii) beside many sparse pixels seeded at the search
// limit: the median is the sparse radius, and two of it made the core's queries read
// hundreds of photons each (thin_glass: 1.2 s a caustic estimate instead of 8 ms). The
// chosen cells cost far less in total than two medians would.
TEST(SppmCellSize, SparsePixelsDoNotSetTheCellsOfADenseCore) {
    std::vector<uint32_t> h(kBins, 0);
    const int dense = binOf(1.0f / 64), sparse = binOf(0.999f);
    h[dense] = 2000;
    h[sparse] = 5000;
    const SppmRadiusBins bins{h, 1.0f};
    const double median = sppmMedianRadius(bins);
    EXPECT_NEAR(median, bins.radius(sparse), 1e-6);
    const double c = sppmCellSize(bins, kK, kMaxCells, kMaxExamined);
    auto total = [&](double cell) {
        return 2000 * work(bins.radius(dense), cell) + 5000 * work(bins.radius(sparse), cell);
    };
    EXPECT_LT(c, median) << "the dense core shrinks the cells";
    EXPECT_LT(total(c), 0.5 * total(2 * median));
    // And it is the best of the candidates around it.
    EXPECT_LE(total(c), total(c * 1.19) * (1 + 1e-9));
    EXPECT_LE(total(c), total(c / 1.19) * (1 + 1e-9));
}

// A walk past a budget is truncated (biased): the size chosen truncates the fewest
// queries. One pixel at the limit beside a million in a very dense core: the cells
// serve the core (its queries stay within the photon budget) and only the lone
// sparse walk passes the cell budget — not the other way round.
TEST(SppmCellSize, TheFewestQueriesAreTruncated) {
    std::vector<uint32_t> h(kBins, 0);
    const int dense = binOf(1.0f / 2048), sparse = binOf(0.999f);
    h[dense] = 1'000'000;
    h[sparse] = 1;
    const SppmRadiusBins bins{h, 1.0f};
    const double c = sppmCellSize(bins, kK, kMaxCells, kMaxExamined);
    const double R = bins.radius(dense);
    EXPECT_LE(kK / 3.14159265358979 * std::pow(2 + c / R, 2), double(kMaxExamined));
    EXPECT_LE(std::pow(2 * R / c + 2, 3), double(kMaxCells));
    // Without the dense core, the sparse pixel's walk fits again.
    h[dense] = 0;
    const double alone = sppmCellSize({h, 1.0f}, kK, kMaxCells, kMaxExamined);
    EXPECT_LE(std::pow(2 * bins.radius(sparse) / alone + 2, 3), double(kMaxCells));
}

}  // namespace pf
