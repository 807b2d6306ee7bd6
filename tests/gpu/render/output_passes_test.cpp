// The output stages (render/resolve_pass, tonemap_pass, error_estimate_pass) on small
// images against their CPU twins (render/output_reference.h) and against values worked
// out by hand. 150×70 pixels: 10 500 threads, so work groups end part-way (resolve runs
// three threads a pixel, 31 500).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gl/buffer.h"
#include "render/error_estimate_pass.h"
#include "render/output_reference.h"
#include "render/resolve_pass.h"
#include "render/tonemap_pass.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

constexpr uint32_t kPixels = 150 * 70;

// Deterministic sums in [0, scale): no two neighbours alike.
std::vector<float> sums(uint32_t seed, float scale) {
    std::vector<float> v(size_t(kPixels) * 3);
    for (size_t i = 0; i < v.size(); ++i) v[i] = scale * float(((i + seed) * 2654435761u) % 1000) / 1000.0f;
    return v;
}

gl::Buffer upload(const std::vector<float>& v) { return gl::Buffer(v.size() * sizeof(float), v.data()); }

uint32_t channel(uint32_t rgba, int k) { return (rgba >> (8 * k)) & 0xffu; }

TEST(ImageResolve, IsTheMeanOfAllPassesAsOnTheCpu) {
    test::gpuContext();
    const std::vector<float> even = sums(1, 20.0f), odd = sums(7, 20.0f);
    const gl::Buffer evenBuffer = upload(even), oddBuffer = upload(odd);
    gl::Buffer resolved(even.size() * sizeof(float));
    ImageResolve resolve;
    for (uint32_t passes : {1u, 2u, 7u}) {
        resolve.run(evenBuffer, oddBuffer, resolved, kPixels, passes);
        const std::vector<float> got = resolved.download<float>(even.size());
        const std::vector<float> want = resolveReference(even, odd, passes);
        size_t bad = 0;
        for (size_t i = 0; i < got.size(); ++i)
            if (std::fabs(got[i] - want[i]) > 1e-6f * std::fabs(want[i]) + 1e-7f && bad++ < 5)
                ADD_FAILURE() << "passes " << passes << ", element " << i << ": " << got[i] << ", want " << want[i];
        EXPECT_EQ(bad, 0u) << "passes " << passes;
    }
    // By hand: 3 and 5 over 4 passes are 2, in the last element too.
    std::vector<float> e(size_t(kPixels) * 3, 3.0f), o(size_t(kPixels) * 3, 5.0f);
    resolve.run(upload(e), upload(o), resolved, kPixels, 4);
    const std::vector<float> two = resolved.download<float>(e.size());
    EXPECT_EQ(two.front(), 2.0f);
    EXPECT_EQ(two.back(), 2.0f);
    // Before the first pass: black, not a division by zero.
    resolve.run(evenBuffer, oddBuffer, resolved, kPixels, 0);
    for (float v : resolved.download<float>(even.size())) ASSERT_EQ(v, 0.0f);
}

TEST(ImageResolve, WritesNoMoreThanItsPixels) {
    test::gpuContext();
    const std::vector<float> even = sums(3, 1.0f), odd = sums(4, 1.0f);
    const std::vector<float> sentinel(size_t(kPixels) * 3, -7.0f);
    gl::Buffer resolved = upload(sentinel);
    ImageResolve().run(upload(even), upload(odd), resolved, kPixels - 10, 2);
    const std::vector<float> got = resolved.download<float>(sentinel.size());
    for (size_t i = size_t(kPixels - 10) * 3; i < got.size(); ++i) ASSERT_EQ(got[i], -7.0f) << i;
    EXPECT_NE(got[0], -7.0f);
}

TEST(ToneMap, ClampAndAcesMatchTheCpuWithinOneLevel) {
    test::gpuContext();
    // Radiance over four decades, with the edge cases at the front.
    std::vector<float> resolved = sums(11, 4.0f);
    const float specials[] = {0.0f, 1.0f, 0.5f, 0.0031308f, -2.0f, 1e9f, std::numeric_limits<float>::quiet_NaN(),
                              0.2f, 0.2f, 3e4f, 0.001f, 0.01f};
    for (size_t i = 0; i < std::size(specials); ++i) resolved[i] = specials[i];
    const gl::Buffer in = upload(resolved);
    gl::Buffer display(size_t(kPixels) * sizeof(uint32_t));
    ToneMap toneMap;
    for (ToneCurve curve : {ToneCurve::kClamp, ToneCurve::kAces})
        for (float exposure : {0.0f, -1.5f, 2.0f}) {
            toneMap.run(in, display, kPixels, exposure, curve);
            const std::vector<uint32_t> got = display.download<uint32_t>(kPixels);
            const std::vector<uint32_t> want = toneMapReference(resolved, exposure, curve);
            size_t bad = 0;
            for (uint32_t p = 0; p < kPixels; ++p) {
                EXPECT_EQ(got[p] >> 24, 255u) << "alpha, pixel " << p;
                for (int k = 0; k < 3; ++k)
                    if (std::abs(int(channel(got[p], k)) - int(channel(want[p], k))) > 1 && bad++ < 5)
                        ADD_FAILURE() << "curve " << uint32_t(curve) << ", exposure " << exposure << ", pixel " << p
                                      << " channel " << k << ": " << channel(got[p], k) << ", want "
                                      << channel(want[p], k);
            }
            EXPECT_EQ(bad, 0u);
        }
}

TEST(ToneMap, KnownValues) {
    test::gpuContext();
    // Pixel 0: (0, 1, 0.5); pixel 1: (-2, 1e9, NaN) → all black (a NaN pixel is dropped);
    // pixel 2: (0.2, 0.2, inf).
    std::vector<float> resolved = {0.0f, 1.0f, 0.5f, -2.0f, 1e9f, std::numeric_limits<float>::quiet_NaN(),
                                   0.2f, 0.2f, std::numeric_limits<float>::infinity()};
    gl::Buffer display(3 * sizeof(uint32_t));
    ToneMap toneMap;
    toneMap.run(upload(resolved), display, 3, 0.0f, ToneCurve::kClamp);
    std::vector<uint32_t> got = display.download<uint32_t>(3);
    EXPECT_EQ(channel(got[0], 0), 0u);
    EXPECT_EQ(channel(got[0], 1), 255u) << "1 is white under clamp";
    // sRGB(0.5) = 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354 → 187.5, one level either way.
    EXPECT_NEAR(double(channel(got[0], 2)), 187.5, 0.6);
    EXPECT_EQ(got[1], 255u << 24) << "NaN: black, opaque";
    EXPECT_EQ(channel(got[2], 2), 255u) << "infinity saturates";
    // One stop up: 0.5 → 1 (white), 0.2 → 0.4 → sRGB 0.6654 → 169.7.
    toneMap.run(upload(resolved), display, 3, 1.0f, ToneCurve::kClamp);
    got = display.download<uint32_t>(3);
    EXPECT_EQ(channel(got[0], 2), 255u);
    EXPECT_NEAR(double(channel(got[2], 0)), 169.7, 0.8);
    // ACES keeps 1 below white: (2.51 + 0.03) / (2.43 + 0.59 + 0.14) = 0.8038 → sRGB 0.9086 → 231.7.
    toneMap.run(upload(resolved), display, 3, 0.0f, ToneCurve::kAces);
    got = display.download<uint32_t>(3);
    EXPECT_NEAR(double(channel(got[0], 1)), 231.7, 0.8);
    // The settings' curves are the shader's u_curve values.
    EXPECT_EQ(uint32_t(settingNamed<ToneCurve>("clamp")), 0u);
    EXPECT_EQ(uint32_t(settingNamed<ToneCurve>("aces")), 1u);
}

TEST(ErrorEstimate, MatchesTheCpuAndTheValuesWorkedOut) {
    test::gpuContext();
    const std::vector<float> even = sums(5, 10.0f), odd = sums(9, 10.0f);
    gl::Buffer scratch(ErrorEstimate::scratchBytes(kPixels)), result(sizeof(uint32_t));
    EXPECT_GE(scratch.size(), size_t(kPixels + WORKGROUP_SIZE - 1) / WORKGROUP_SIZE * sizeof(float));
    ErrorEstimate estimate;
    for (auto [evenPasses, oddPasses] : {std::pair{1u, 1u}, std::pair{4u, 3u}, std::pair{16u, 16u}}) {
        const float got = estimate.run(upload(even), upload(odd), scratch, result, kPixels, evenPasses, oddPasses);
        const double want = errorEstimateReference(even, odd, evenPasses, oddPasses);
        EXPECT_GT(want, 0.0);
        EXPECT_NEAR(got, want, 1e-4 * want) << evenPasses << " even, " << oddPasses << " odd passes";
    }
    // Equal halves: no variance seen at all.
    EXPECT_EQ(estimate.run(upload(even), upload(even), scratch, result, kPixels, 3, 3), 0.0f);
    // By hand: E = 2, O = 0 everywhere over one pass each: M = 1, and every term is
    // (2 - 0)^2 / (4 (1 + 0.01)) = 1 / 1.01.
    const std::vector<float> twos(size_t(kPixels) * 3, 2.0f), zeros(size_t(kPixels) * 3, 0.0f);
    EXPECT_NEAR(estimate.run(upload(twos), upload(zeros), scratch, result, kPixels, 1, 1), 1.0 / 1.01, 1e-5);
    // Before both halves have a pass there is nothing to compare.
    EXPECT_EQ(estimate.run(upload(twos), upload(zeros), scratch, result, kPixels, 1, 0), 0.0f);
    EXPECT_EQ(errorEstimateReference(twos, zeros, 1, 0), 0.0);
}

}  // namespace
}  // namespace pf
