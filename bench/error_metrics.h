// Error of a rendered image against a reference, as the benchmark reports it
// (DESIGN.md, "Quality"):
//   relMSE = mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01)
//   RMSE   = sqrt(mean of (x - ref)^2)
// and the ratio of the image's mean to the reference's mean, which catches a biased
// (too dark, too bright) result long before relMSE notices it. Non-finite pixels
// are counted, left out of the sums, and make a run fail.
// Blotches (issue 27, item 5): the same relMSE between the two images' means over
// blocks of 4x4 and 16x16 pixels (over the pixels finite in both; blocks with none are
// left out). Grain averages away in a block, low-frequency error (a density estimate's
// blotches, a wrong shade of a whole wall) does not: where relMseBlocks16 stays while
// relMse falls, what is left is blotches.
#pragma once

#include <cstdint>

#include "image/image.h"

namespace pf::bench {

struct ImageComparison {
    double relMse = 0;
    double rmse = 0;
    double meanRatio = 1;      // mean(x) / mean(ref) over finite values
    uint64_t nonFinite = 0;    // pixels with a NaN or Inf channel
    double relMseBlocks4 = 0;  // relMSE of the 4x4-block means
    double relMseBlocks16 = 0; // relMSE of the 16x16-block means
};

// relMSE between the means of `block` x `block` pixel blocks (NaN when no block has a
// pixel finite in both).
double blockRelMse(const Image& image, const Image& reference, int block);

// Raises std::invalid_argument when the two images differ in size.
ImageComparison compareImages(const Image& image, const Image& reference);

// Pixels with a NaN or Inf in any channel.
uint64_t countNonFinite(const Image& image);

}  // namespace pf::bench
