// The output stages in plain C++, as their shaders compute them, for the GPU tests
// (tests/gpu/render/output_passes_test.cpp): what resolve.comp, tonemap.comp and
// error_estimate.comp + error_reduce.comp give for the same sums, within float rounding
// (the GPU sums the error in a tree of floats, this in doubles).
#pragma once

#include <cstdint>
#include <vector>

#include "render/tonemap_pass.h"

namespace pf {

// (even + odd) / passes, element by element; zeros for 0 passes.
std::vector<float> resolveReference(const std::vector<float>& evenSum, const std::vector<float>& oddSum,
                                    uint32_t passes);
// One RGBA8 pixel (R in the low byte, alpha 255) per 3 floats of `resolved`.
std::vector<uint32_t> toneMapReference(const std::vector<float>& resolved, float exposure, ToneCurve curve);
// The relMSE estimate; 0 when either pass count is 0.
double errorEstimateReference(const std::vector<float>& evenSum, const std::vector<float>& oddSum,
                              uint32_t evenPasses, uint32_t oddPasses);

}  // namespace pf
