// The environment image's tables (render/environment_map.h): the map from directions to
// image coordinates and back, the pdf over the sphere (it integrates to one, is
// proportional to luminance where the image is, and is what the sampler draws by, by
// chi-square), and the radiance integral the light's power follows.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/constants.hpp>

#include "render/environment_map.h"

namespace pf {
namespace {

constexpr double kPi = glm::pi<double>();

// A w x h image of varied texels: a gradient, a bright spot and a black band.
EnvironmentLight testImage(uint32_t w, uint32_t h, float rotation = 0.0f) {
    EnvironmentLight e;
    e.image = "test.hdr";
    e.width = w;
    e.height = h;
    e.rotation = rotation;
    e.rgb.resize(3 * size_t(w) * h);
    for (uint32_t j = 0; j < h; ++j)
        for (uint32_t i = 0; i < w; ++i) {
            float* c = &e.rgb[3 * (size_t(j) * w + i)];
            const float v = 0.2f + float(i) / w + 0.5f * float(j) / h;
            c[0] = v;
            c[1] = 0.5f * v;
            c[2] = 2.0f * v;
            if (i == w / 3 && j == h / 4) c[0] = c[1] = c[2] = 40.0f;
            if (j == h - 2) c[0] = c[1] = c[2] = 0.0f;
        }
    return e;
}

// The integral of f over the sphere by a midpoint rule in (cos theta, phi).
template <typename F>
double overSphere(F f, int n = 800) {
    double sum = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < 2 * n; ++b) {
            const double z = 1.0 - 2.0 * (a + 0.5) / n, phi = 2.0 * kPi * (b + 0.5) / (2 * n);
            const double r = std::sqrt(1.0 - z * z);
            sum += f(glm::vec3(float(r * std::cos(phi)), float(z), float(r * std::sin(phi))));
        }
    return sum * 4.0 * kPi / (2.0 * n * n);
}

}  // namespace

TEST(EnvironmentMap, DirectionsAndImageCoordinatesAreInverse) {
    // The top row is +y, the middle column +x, u grows towards +z (at u = 3/4).
    EXPECT_NEAR(environmentUv(0.0f, {0, 1, 0}).y, 0.0f, 1e-6f);
    EXPECT_NEAR(environmentUv(0.0f, {1, 0, 0}).x, 0.5f, 1e-6f);
    EXPECT_NEAR(environmentUv(0.0f, {0, 0, 1}).x, 0.75f, 1e-6f);
    // Rotated by 90 degrees about +y, +x shows what the unrotated image shows at
    // R_y(90) (1, 0, 0) = (0, 0, -1): u = 1/4.
    EXPECT_NEAR(environmentUv(float(kPi / 2), {1, 0, 0}).x, 0.25f, 1e-5f);
    for (float rotation : {0.0f, 0.7f, -2.0f})
        for (glm::vec2 uv : {glm::vec2(0.1f, 0.2f), glm::vec2(0.6f, 0.9f), glm::vec2(0.95f, 0.5f)}) {
            const glm::vec3 w = environmentDirection(rotation, uv);
            EXPECT_NEAR(glm::length(w), 1.0f, 1e-5f);
            const glm::vec2 back = environmentUv(rotation, w);
            EXPECT_NEAR(back.x, uv.x, 1e-5f);
            EXPECT_NEAR(back.y, uv.y, 1e-5f);
        }
}

TEST(EnvironmentMap, ConstantIsUniformOverTheSphere) {
    const EnvironmentMap map = buildEnvironmentMap(EnvironmentLight{});
    EXPECT_EQ(map.width, 0u);
    EXPECT_TRUE(map.texels.empty());
    EXPECT_NEAR(map.luminanceIntegral, 4 * kPi, 1e-9);
    EXPECT_NEAR(environmentPdf(map, {0, 1, 0}), 0.25 / kPi, 1e-9);
    double pdf = 0;
    const glm::vec3 w = sampleEnvironment(map, {0.3f, 0.8f}, &pdf);
    EXPECT_NEAR(glm::length(w), 1.0f, 1e-5f);
    EXPECT_NEAR(pdf, 0.25 / kPi, 1e-9);
}

// The pdf is a density over the sphere, zero on the black row, and within each row
// proportional to the texels' luminance.
TEST(EnvironmentMap, PdfIntegratesToOneAndFollowsLuminance) {
    for (float rotation : {0.0f, 1.3f}) {
        const EnvironmentLight image = testImage(16, 8, rotation);
        const EnvironmentMap map = buildEnvironmentMap(image);
        ASSERT_EQ(map.cdf.size(), size_t(8 + 1 + 8 * 17));
        EXPECT_NEAR(overSphere([&](glm::vec3 w) { return environmentPdf(map, w); }), 1.0, 2e-3);
        // The luminance integral by the same rule.
        const double integral = overSphere([&](glm::vec3 w) {
            const glm::vec2 uv = environmentUv(rotation, w);
            const int i = std::min(int(uv.x * 16), 15), j = std::min(int(uv.y * 8), 7);
            const float* c = &image.rgb[3 * (size_t(j) * 16 + i)];
            return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        });
        EXPECT_NEAR(map.luminanceIntegral, integral, 2e-3 * integral);
        // The black row (j = 6: v in [0.75, 0.875]) is never drawn.
        EXPECT_EQ(environmentPdf(map, environmentDirection(rotation, {0.3f, 0.8f})), 0.0);
        // In one row, pdf ratio = luminance ratio (a and b: columns 2 and 12 of row 1).
        const double a = environmentPdf(map, environmentDirection(rotation, {2.5f / 16, 1.5f / 8}));
        const double b = environmentPdf(map, environmentDirection(rotation, {12.5f / 16, 1.5f / 8}));
        const auto lum = [&](int i, int j) {
            const float* c = &image.rgb[3 * (size_t(j) * 16 + i)];
            return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        };
        EXPECT_NEAR(a / b, lum(2, 1) / lum(12, 1), 1e-4);
    }
}

// Samples land in each texel as often as the pdf says (the texel's probability is its
// pdf times its solid angle): chi-square over the 128 texels, 0.1 % critical value.
TEST(EnvironmentMap, SamplerDrawsByItsPdf) {
    const EnvironmentLight image = testImage(16, 8, 0.4f);
    const EnvironmentMap map = buildEnvironmentMap(image);
    std::mt19937 rng(29);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    const int n = 200000;
    std::vector<double> counts(16 * 8, 0.0);
    for (int k = 0; k < n; ++k) {
        double pdf = 0;
        const glm::vec3 w = sampleEnvironment(map, {uniform(rng), uniform(rng)}, &pdf);
        ASSERT_GT(pdf, 0.0);
        EXPECT_NEAR(pdf, environmentPdf(map, w), 1e-3 * pdf);
        const glm::vec2 uv = environmentUv(map.rotation, w);
        counts[std::min(int(uv.y * 8), 7) * 16 + std::min(int(uv.x * 16), 15)] += 1;
    }
    double chi2 = 0;
    int cells = 0;
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 16; ++i) {
            // The texel's probability by the pdf integrated over it (midpoint in cos theta, phi).
            double p = 0;
            const int m = 16;
            for (int a = 0; a < m; ++a)
                for (int b = 0; b < m; ++b) {
                    const double v = (j + (a + 0.5) / m) / 8, u = (i + (b + 0.5) / m) / 16;
                    const double dOmega = 2 * kPi * kPi * std::sin(kPi * v) / (16.0 * 8.0 * m * m);
                    p += environmentPdf(map, environmentDirection(map.rotation, {float(u), float(v)})) * dOmega;
                }
            const double expected = n * p;
            if (expected == 0) {
                EXPECT_EQ(counts[j * 16 + i], 0.0);
                continue;
            }
            chi2 += (counts[j * 16 + i] - expected) * (counts[j * 16 + i] - expected) / expected;
            ++cells;
        }
    EXPECT_EQ(cells, 16 * 7);
    EXPECT_LT(chi2, 157.0);  // chi-square 0.1 % critical value, 111 degrees of freedom: 157.6
}

}  // namespace pf
