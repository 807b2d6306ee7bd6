// Images as the engine hands them out: linear RGB float radiance (EXR results and
// checkpoints) and tone-mapped RGBA8 (PNG previews and tiles).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pf {

// A render pass beside the image (docs/render_passes.md): Blender's pass name ("Depth",
// "Denoising Albedo") and channel names ("Z"; "R", "G", "B"), the values interleaved.
struct ImageLayer {
    std::string name;
    std::vector<std::string> channels;
    std::vector<float> values;  // width * height * channels.size(), row 0 at the top
    float at(int width, int x, int y, int c) const { return values[(size_t(y) * width + x) * channels.size() + c]; }
};

struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;  // width * height * 3, row 0 at the top
    // The render passes asked for (RenderSettings::renderPasses); empty: the image alone.
    std::vector<ImageLayer> layers;
    float at(int x, int y, int c) const { return rgb[(size_t(y) * width + x) * 3 + c]; }
    const ImageLayer* layer(const std::string& name) const {
        for (const ImageLayer& l : layers)
            if (l.name == name) return &l;
        return nullptr;
    }
};

struct DisplayImage {
    int width = 0;
    int height = 0;
    std::vector<uint32_t> rgba8;  // packUnorm4x8 order: r in the low byte
};

// Key/value strings stored in the EXR header (scene hash, settings, passes, time).
using ImageMetadata = std::map<std::string, std::string>;

}  // namespace pf
