// The image's per-pixel buffers — the even and odd sums, the resolved mean, the
// display words, SPPM's per-pixel statistics — processed in bands of consecutive
// pixels, each of which fits one storage block: a 4096x4096 sum is 192 MiB, more than
// the 128 MiB block OpenGL guarantees. Each buffer stays one buffer object; a pass
// over the image runs once a band with the band's range bound (ranges start at
// multiples of GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT), and an eye wave never
// crosses a band, so accumulate and SPPM see one band's range. An image that fits one
// block is one band, and every pass runs as it did without bands.
// SPPM's statistics are laid out band by band, each band [map][slot layer][pixel],
// which for one band is the plain [map][layer][pixel] of checkpoints
// (PhotonMaps::downloadSppm converts).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace pf {

class ImageBands {
public:
    ImageBands() = default;
    ImageBands(uint32_t pixels, uint32_t bandPixels)
        : m_pixels(pixels), m_band(std::max<uint32_t>(1, std::min(bandPixels, std::max<uint32_t>(pixels, 1)))) {}
    uint32_t pixels() const { return m_pixels; }
    uint32_t count() const { return m_pixels == 0 ? 1 : (m_pixels + m_band - 1) / m_band; }
    uint32_t first(uint32_t band) const { return band * m_band; }
    uint32_t size(uint32_t band) const { return std::min(m_band, m_pixels - first(band)); }
    uint32_t bandOf(uint32_t pixel) const { return pixel / m_band; }

private:
    uint32_t m_pixels = 0;
    uint32_t m_band = 1;
};

// The eye wave and the bands for an image of `pixels`: the wave at most `wave` paths
// and small enough that its buffers (`pathBytes` a path, per buffer) fit a block;
// bands of whole waves whose per-pixel buffers (`pixelBytes` in the largest) fit a
// block, starting at multiples of `alignment` bytes in every buffer. Pure, so tests
// check it without a context.
struct ImageSplit {
    uint32_t wave = 0;
    ImageBands bands;
};
ImageSplit splitImage(uint32_t pixels, uint32_t wave, size_t pathBytes, size_t pixelBytes, size_t blockBytes,
                      size_t alignment);

}  // namespace pf
