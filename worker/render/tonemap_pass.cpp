#include "render/tonemap_pass.h"

#include <algorithm>

#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

ToneMap::ToneMap(const gl::Defines& variant) : m_program("render/tonemap.comp", variant) {}

void ToneMap::run(const gl::Buffer& resolved, const gl::Buffer& display, uint32_t pixels, float exposure,
                  ToneCurve curve) {
    run(resolved, display, ImageBands(pixels, pixels), exposure, curve);
}

void ToneMap::run(const gl::Buffer& resolved, const gl::Buffer& display, const ImageBands& bands, float exposure,
                  ToneCurve curve) {
    m_program.set("u_exposure", exposure);
    m_program.set("u_curve", uint32_t(curve));
    for (uint32_t b = 0; b < bands.count(); ++b) {
        const size_t n = bands.size(b);
        resolved.bindStorageRange(BINDING_RESOLVED, size_t(bands.first(b)) * 3 * sizeof(float),
                                  std::max<size_t>(n * 3 * sizeof(float), 16));
        display.bindStorageRange(BINDING_DISPLAY, size_t(bands.first(b)) * sizeof(uint32_t),
                                 std::max<size_t>(n * sizeof(uint32_t), 16));
        m_program.set("u_pixelCount", bands.size(b));
        gl::dispatch("output: tonemap", m_program, n);
    }
}

}  // namespace pf
