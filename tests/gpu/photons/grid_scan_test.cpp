// The GPU exclusive prefix sum (grid_scan_pass.h) against std::exclusive_scan.
#include <gtest/gtest.h>

#include <numeric>
#include <random>
#include <vector>

#include "gl/buffer.h"
#include "photons/grid_scan_pass.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

std::vector<uint32_t> randomCounts(size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<uint32_t> v(n);
    // Mostly small counts with runs of zeros, like photons per cell.
    for (auto& x : v) x = rng() % 4 == 0 ? 0 : rng() % 17;
    return v;
}

class GridScan : public testing::TestWithParam<size_t> {};

TEST_P(GridScan, MatchesExclusiveScan) {
    test::gpuContext();
    const size_t n = GetParam();
    const std::vector<uint32_t> values = randomCounts(n, uint32_t(n));
    std::vector<uint32_t> expected(n);
    std::exclusive_scan(values.begin(), values.end(), expected.begin(), 0u);

    gl::Buffer in = gl::Buffer::of(values);
    gl::Buffer out(n * sizeof(uint32_t));
    GridScanPass scan;
    scan.run(in, out, uint32_t(n));
    const std::vector<uint32_t> got = out.download<uint32_t>(n);
    size_t wrong = 0, first = n;
    for (size_t i = 0; i < n; ++i)
        if (got[i] != expected[i] && wrong++ == 0) first = i;
    EXPECT_EQ(wrong, 0u) << "first mismatch at " << first << " of " << n;
}

INSTANTIATE_TEST_SUITE_P(Sizes, GridScan,
                         testing::Values(size_t(1), size_t(511), size_t(512), size_t(513), size_t(100000),
                                         (size_t(1) << 20) + 7),
                         [](const testing::TestParamInfo<size_t>& info) {
                             return "n" + std::to_string(info.param);
                         });

TEST(GridScanEmptyIsZero, EmptyCellsStartAtZeroOverSeveralLevels) {
    test::gpuContext();
    const size_t n = 3 * GridScanPass::kBlock * GridScanPass::kBlock + 5;  // three levels
    const std::vector<uint32_t> values = randomCounts(n, 99);
    std::vector<uint32_t> expected(n);
    std::exclusive_scan(values.begin(), values.end(), expected.begin(), 0u);
    for (size_t i = 0; i < n; ++i)
        if (values[i] == 0) expected[i] = 0;

    gl::Buffer in = gl::Buffer::of(values);
    gl::Buffer out(n * sizeof(uint32_t));
    GridScanPass scan;
    scan.run(in, out, uint32_t(n), true);
    EXPECT_EQ(out.download<uint32_t>(n), expected);
}

TEST(GridScanReuse, ShorterRunAfterLongerReusesScratch) {
    test::gpuContext();
    GridScanPass scan;
    for (size_t n : {size_t(70000), size_t(600), size_t(3)}) {
        const std::vector<uint32_t> values = randomCounts(n, uint32_t(n) + 1);
        std::vector<uint32_t> expected(n);
        std::exclusive_scan(values.begin(), values.end(), expected.begin(), 0u);
        gl::Buffer in = gl::Buffer::of(values);
        gl::Buffer out(n * sizeof(uint32_t));
        scan.run(in, out, uint32_t(n));
        EXPECT_EQ(out.download<uint32_t>(n), expected) << "n = " << n;
    }
}

}  // namespace
}  // namespace pf
