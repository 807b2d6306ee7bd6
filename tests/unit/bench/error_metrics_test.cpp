// The bench's error metrics: relMSE, and its block-mean versions that tell blotches
// (low-frequency error) from grain (bench/error_metrics.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "error_metrics.h"

namespace pf::bench {
namespace {

Image flat(int w, int h, float v) {
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.assign(size_t(w) * h * 3, v);
    return img;
}

}  // namespace

// Grain (independent noise per pixel) averages away in blocks; a blotch (the same
// error over a 16x16 patch) does not. Both images have about the same per-pixel relMSE.
TEST(ErrorMetrics, BlockMeansTellBlotchesFromGrain) {
    const Image ref = flat(64, 64, 1.0f);
    Image grain = ref, blotch = ref;
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> sign(0, 1);
    for (float& v : grain.rgb) v = 1.0f + (sign(rng) ? 0.1f : -0.1f);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c)
                blotch.rgb[(size_t(y) * 64 + x) * 3 + c] = 1.0f + (((x / 16) + (y / 16)) % 2 ? 0.1f : -0.1f);
    const ImageComparison g = compareImages(grain, ref), b = compareImages(blotch, ref);
    EXPECT_NEAR(g.relMse, b.relMse, 1e-6);
    EXPECT_NEAR(b.relMseBlocks16, b.relMse, 1e-6) << "a blotch the size of a block stays whole";
    EXPECT_NEAR(b.relMseBlocks4, b.relMse, 1e-6);
    EXPECT_LT(g.relMseBlocks4, g.relMse / 8) << "grain falls as 1/16 in 4x4 blocks";
    EXPECT_LT(g.relMseBlocks16, g.relMse / 100) << "and as 1/256 in 16x16 blocks";
}

// Pixels NaN in the reference (the mask) are left out of their block; a block with
// none left is left out; a partial block at the edge counts its pixels.
TEST(ErrorMetrics, BlocksSkipMaskedPixelsAndKeepPartialEdges) {
    Image ref = flat(20, 20, 2.0f);
    Image img = flat(20, 20, 2.0f);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            for (int c = 0; c < 3; ++c) {
                ref.rgb[(size_t(y) * 20 + x) * 3 + c] = std::nanf("");
                img.rgb[(size_t(y) * 20 + x) * 3 + c] = 100.0f;  // would dominate if counted
            }
    for (int y = 16; y < 20; ++y)
        for (int x = 16; x < 20; ++x)
            for (int c = 0; c < 3; ++c) img.rgb[(size_t(y) * 20 + x) * 3 + c] = 3.0f;
    // 4x4 blocks: 25, one masked: 24 blocks x 3 channels, one block off by 1.
    EXPECT_NEAR(blockRelMse(img, ref, 4), 1.0 / (4.01 * 24), 1e-9);
    // 16x16 blocks: 4, the partial corner block (16..19)^2 holds the whole 4x4 error.
    EXPECT_NEAR(blockRelMse(img, ref, 16), 1.0 / (4.01 * 4), 1e-9);
    EXPECT_TRUE(std::isnan(blockRelMse(flat(4, 4, 1.0f), [] {
        Image m = flat(4, 4, std::nanf(""));
        return m;
    }(), 4)));
}

}  // namespace pf::bench
