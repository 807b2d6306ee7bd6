// Comparing rendered images in tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "image/image.h"

namespace pf::test {

// Largest difference relative to the image's mean: 0 for identical renders.
inline double relativeDifference(const Image& a, const Image& b) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    double mean = 0, worst = 0;
    for (size_t i = 0; i < a.rgb.size() && i < b.rgb.size(); ++i) {
        mean += a.rgb[i];
        worst = std::max(worst, double(std::abs(a.rgb[i] - b.rgb[i])));
    }
    mean /= double(std::max<size_t>(a.rgb.size(), 1));
    return worst / std::max(mean, 1e-12);
}

}  // namespace pf::test
