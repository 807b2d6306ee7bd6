// Chi-square tests of the GPU sampling routines (lib/sampling.glsl): samples drawn
// on the GPU are binned into cells of equal probability under the routine's pdf,
// and the chi-square statistic must stay below its 0.1% critical value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "gl/buffer.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

constexpr uint32_t kSamples = 200000;
constexpr int kBinsA = 10, kBinsB = 20;  // 200 cells, 199 degrees of freedom
// Chi-square 0.1% critical value for 199 degrees of freedom.
constexpr double kCritical = 267.0;

std::vector<glm::vec4> draw(uint32_t routine, float param = 0.0f) {
    test::gpuContext();
    gl::Buffer out(kSamples * sizeof(glm::vec4));
    out.bindStorage(BINDING_TEST_OUT);
    gl::ComputeProgram program("tests/sampling_query.comp");
    program.set("u_count", kSamples);
    program.set("u_routine", routine);
    program.set("u_param", param);
    gl::dispatch("test: sampling", program, kSamples);
    return out.download<glm::vec4>(kSamples);
}

// `cell` maps a sample to (a, b) in [0,1)^2, uniform when the routine is right.
template <typename Cell>
double chiSquare(const std::vector<glm::vec4>& samples, Cell cell) {
    std::vector<double> counts(kBinsA * kBinsB, 0.0);
    for (const auto& s : samples) {
        glm::vec2 ab = cell(glm::vec3(s));
        int a = std::clamp(int(ab.x * kBinsA), 0, kBinsA - 1);
        int b = std::clamp(int(ab.y * kBinsB), 0, kBinsB - 1);
        counts[a * kBinsB + b] += 1;
    }
    const double expected = double(samples.size()) / counts.size();
    double chi2 = 0;
    for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
    return chi2;
}

float phiOf(glm::vec3 d) {
    return (std::atan2(d.y, d.x) + 3.14159265f) / (2 * 3.14159265f);
}

}  // namespace

TEST(Sampling, CosineHemisphereIsCosineDistributed) {
    auto s = draw(0);
    for (const auto& d : s) ASSERT_GE(d.z, 0.0f);
    // cos theta has cdf cos^2 theta on the hemisphere: uniform in cos^2, and in phi.
    EXPECT_LT(chiSquare(s, [](glm::vec3 d) { return glm::vec2(d.z * d.z, phiOf(d)); }), kCritical);
}

TEST(Sampling, UniformSphereIsUniform) {
    auto s = draw(1);
    EXPECT_LT(chiSquare(s, [](glm::vec3 d) { return glm::vec2(0.5f * (d.z + 1), phiOf(d)); }), kCritical);
}

TEST(Sampling, UniformConeIsUniformInsideTheCone) {
    const float cosMax = 0.6f;
    auto s = draw(2, cosMax);
    for (const auto& d : s) ASSERT_GE(d.z, cosMax - 1e-5f);
    EXPECT_LT(chiSquare(s, [&](glm::vec3 d) { return glm::vec2((1 - d.z) / (1 - cosMax), phiOf(d)); }),
              kCritical);
}

TEST(Sampling, TriangleBarycentricsAreUniformOverTheArea) {
    auto s = draw(3);
    // For uniform points, w = b1 + b2 has pdf 2w (cdf w^2) and b2 / w is uniform.
    EXPECT_LT(chiSquare(s,
                        [](glm::vec3 b) {
                            const float w = b.x + b.y;
                            return glm::vec2(w * w, w > 0 ? b.y / w : 0.0f);
                        }),
              kCritical);
}

// Every eye-path vertex of a pass draws from its own stream: the final-gather rays of
// one pixel share its pixel and depth and differ only by their slot layer, and before
// issue 11 they drew the same numbers (and made the same choice at every glass hit).
TEST(Sampling, GatherRaysOfAPixelDrawIndependentStreams) {
    test::gpuContext();
    const uint32_t layers = 65;  // the eye path and 64 gather rays, the most allowed
    const uint32_t n = 16 * layers;
    gl::Buffer out(n * sizeof(glm::vec4));
    out.bindStorage(BINDING_TEST_OUT);
    gl::ComputeProgram program("tests/eye_rng_query.comp");
    program.set("u_layers", layers);
    gl::dispatch("test: eye rng", program, n);
    const auto numbers = out.download<glm::vec4>(n);
    std::vector<std::pair<float, float>> firsts;
    for (const auto& v : numbers) firsts.emplace_back(v.x, v.y);
    std::sort(firsts.begin(), firsts.end());
    EXPECT_EQ(std::adjacent_find(firsts.begin(), firsts.end()), firsts.end())
        << "two (pixel, depth, layer) streams start alike";
    // The first numbers of one pixel's layers at one depth are uniform, not alike.
    double mean = 0;
    for (uint32_t layer = 0; layer < layers; ++layer) mean += numbers[16 * layer].x;
    EXPECT_NEAR(mean / layers, 0.5, 0.15);
}

}  // namespace pf
