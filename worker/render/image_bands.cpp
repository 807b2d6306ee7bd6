#include "render/image_bands.h"

#include <string>

#include "common/error.h"

namespace pf {

ImageSplit splitImage(uint32_t pixels, uint32_t wave, size_t pathBytes, size_t pixelBytes, size_t blockBytes,
                      size_t alignment) {
    ImageSplit s;
    s.wave = uint32_t(std::min<size_t>(std::max<uint32_t>(wave, 1), blockBytes / std::max<size_t>(pathBytes, 1)));
    const size_t bandMax = blockBytes / std::max<size_t>(pixelBytes, 1);
    if (pixels <= bandMax) {
        s.bands = ImageBands(pixels, pixels);
        return s;
    }
    // Bands of a multiple of `alignment` pixels start at a multiple of `alignment`
    // bytes whatever a pixel's size; waves of that multiple tile them exactly.
    const size_t align = std::max<size_t>(alignment, 1);
    s.wave = uint32_t(std::min<size_t>(s.wave, bandMax) / align * align);
    if (s.wave == 0)
        throw SettingsError("the storage-block limit of " + std::to_string(blockBytes) +
                            " bytes cannot hold an aligned band of the image (" + std::to_string(pixelBytes) +
                            " bytes a pixel)");
    s.bands = ImageBands(pixels, uint32_t(bandMax / s.wave * s.wave));
    return s;
}

}  // namespace pf
