#include "render/output_reference.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"

namespace pf {
namespace {

float aces(float x) { return std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f); }

float encodeSrgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c > 0.0031308f ? 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f : 12.92f * c;
}

// GLSL packUnorm4x8: round(clamp(c, 0, 1) * 255).
uint32_t unorm8(float c) { return uint32_t(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

}  // namespace

std::vector<float> resolveReference(const std::vector<float>& evenSum, const std::vector<float>& oddSum,
                                    uint32_t passes) {
    PF_CHECK_EQ(evenSum.size(), oddSum.size());
    std::vector<float> out(evenSum.size(), 0.0f);
    if (passes == 0) return out;
    for (size_t i = 0; i < out.size(); ++i) out[i] = (evenSum[i] + oddSum[i]) / float(passes);
    return out;
}

std::vector<uint32_t> toneMapReference(const std::vector<float>& resolved, float exposure, ToneCurve curve) {
    PF_CHECK_EQ(resolved.size() % 3, size_t(0));
    std::vector<uint32_t> out(resolved.size() / 3);
    const float scale = std::exp2(exposure);
    for (size_t p = 0; p < out.size(); ++p) {
        float c[3];
        bool nan = false;
        for (int k = 0; k < 3; ++k) {
            c[k] = resolved[3 * p + k] * scale;
            nan = nan || std::isnan(c[k]);
        }
        uint32_t packed = 255u << 24;
        for (int k = 0; k < 3; ++k) {
            float v = nan ? 0.0f : c[k];
            if (curve == ToneCurve::kAces) v = aces(v);
            packed |= unorm8(encodeSrgb(v)) << (8 * k);
        }
        out[p] = packed;
    }
    return out;
}

double errorEstimateReference(const std::vector<float>& evenSum, const std::vector<float>& oddSum,
                              uint32_t evenPasses, uint32_t oddPasses) {
    PF_CHECK_EQ(evenSum.size(), oddSum.size());
    const size_t pixels = evenSum.size() / 3;
    if (evenPasses == 0 || oddPasses == 0 || pixels == 0) return 0.0;
    const double n = double(evenPasses) + oddPasses;
    const double halfShare = double(evenPasses) * oddPasses / (n * n);  // 1/4 for equal halves
    double sum = 0.0;
    for (size_t i = 0; i < evenSum.size(); ++i) {
        const double e = double(evenSum[i]) / evenPasses, o = double(oddSum[i]) / oddPasses;
        const double m = (double(evenSum[i]) + oddSum[i]) / (evenPasses + oddPasses);
        sum += (e - o) * (e - o) * halfShare / (m * m + 0.01);
    }
    return sum / (3.0 * double(pixels));
}

}  // namespace pf
