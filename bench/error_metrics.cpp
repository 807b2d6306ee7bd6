#include "error_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pf::bench {

uint64_t countNonFinite(const Image& image) {
    uint64_t n = 0;
    for (size_t p = 0; p + 2 < image.rgb.size(); p += 3)
        if (!std::isfinite(image.rgb[p]) || !std::isfinite(image.rgb[p + 1]) || !std::isfinite(image.rgb[p + 2])) ++n;
    return n;
}

ImageComparison compareImages(const Image& image, const Image& reference) {
    if (image.width != reference.width || image.height != reference.height ||
        image.rgb.size() != reference.rgb.size())
        throw std::invalid_argument("compareImages(): image " + std::to_string(image.width) + "x" +
                                    std::to_string(image.height) + " against a reference of " +
                                    std::to_string(reference.width) + "x" + std::to_string(reference.height));
    ImageComparison e;
    e.nonFinite = countNonFinite(image);
    double rel = 0, sq = 0, sumX = 0, sumRef = 0;
    size_t n = 0;
    for (size_t i = 0; i < image.rgb.size(); ++i) {
        const double x = image.rgb[i], ref = reference.rgb[i];
        if (!std::isfinite(x) || !std::isfinite(ref)) continue;
        const double d = x - ref;
        rel += d * d / (ref * ref + 0.01);
        sq += d * d;
        sumX += x;
        sumRef += ref;
        ++n;
    }
    if (n == 0) {
        e.relMse = e.rmse = e.meanRatio = std::nan("");
        return e;
    }
    e.relMse = rel / double(n);
    e.rmse = std::sqrt(sq / double(n));
    e.meanRatio = sumRef != 0 ? sumX / sumRef : std::nan("");
    e.relMseBlocks4 = blockRelMse(image, reference, 4);
    e.relMseBlocks16 = blockRelMse(image, reference, 16);
    return e;
}

double blockRelMse(const Image& image, const Image& reference, int block) {
    if (image.width != reference.width || image.height != reference.height || block < 1)
        throw std::invalid_argument("blockRelMse(): images of different sizes, or a block below 1");
    double rel = 0;
    size_t blocks = 0;
    for (int by = 0; by < image.height; by += block)
        for (int bx = 0; bx < image.width; bx += block)
            for (int c = 0; c < 3; ++c) {
                double sumX = 0, sumRef = 0;
                size_t n = 0;
                for (int y = by; y < std::min(by + block, image.height); ++y)
                    for (int x = bx; x < std::min(bx + block, image.width); ++x) {
                        const double v = image.at(x, y, c), r = reference.at(x, y, c);
                        if (!std::isfinite(v) || !std::isfinite(r)) continue;
                        sumX += v;
                        sumRef += r;
                        ++n;
                    }
                if (n == 0) continue;
                const double d = (sumX - sumRef) / double(n), ref = sumRef / double(n);
                rel += d * d / (ref * ref + 0.01);
                ++blocks;
            }
    return blocks ? rel / double(blocks) : std::nan("");
}

}  // namespace pf::bench
