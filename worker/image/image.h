// Images as the engine hands them out: linear RGB float radiance (EXR results and
// checkpoints) and tone-mapped RGBA8 (PNG previews and tiles).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pf {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;  // width * height * 3, row 0 at the top
    float at(int x, int y, int c) const { return rgb[(size_t(y) * width + x) * 3 + c]; }
};

struct DisplayImage {
    int width = 0;
    int height = 0;
    std::vector<uint32_t> rgba8;  // packUnorm4x8 order: r in the low byte
};

// Key/value strings stored in the EXR header (scene hash, settings, passes, time).
using ImageMetadata = std::map<std::string, std::string>;

}  // namespace pf
