// A render of `settings.passes` passes on the test GL context, for GPU tests: the
// resolved image, with every sample finite (a NaN or Inf sample fails the test).
#pragma once

#include <gtest/gtest.h>

#include "render/renderer.h"
#include "support/gpu_context.h"

namespace pf::test {

inline Image renderImage(const Scene& scene, const RenderSettings& settings, RenderStats* stats = nullptr) {
    gpuContext();
    Renderer r(scene, settings);
    for (int i = 0; i < settings.passes; ++i) r.renderPass();
    if (stats) *stats = r.stats();
    EXPECT_EQ(r.stats().nonFiniteSamples, 0u);
    return r.image();
}

// The mean of every channel of every pixel.
inline double meanOf(const Image& img) {
    double s = 0;
    for (float v : img.rgb) s += v;
    return img.rgb.empty() ? 0.0 : s / img.rgb.size();
}

}  // namespace pf::test
