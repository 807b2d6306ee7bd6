#include "render/resolve_pass.h"

#include <algorithm>

#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

ImageResolve::ImageResolve(const gl::Defines& variant) : m_program("render/resolve.comp", variant) {}

void ImageResolve::run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& resolved,
                       uint32_t pixels, uint32_t passes) {
    run(evenSum, oddSum, resolved, ImageBands(pixels, pixels), passes);
}

void ImageResolve::run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& resolved,
                       const ImageBands& bands, uint32_t passes) {
    m_program.set("u_passes", passes);
    for (uint32_t b = 0; b < bands.count(); ++b) {
        const size_t offset = size_t(bands.first(b)) * 3 * sizeof(float);
        const size_t bytes = std::max<size_t>(size_t(bands.size(b)) * 3 * sizeof(float), 16);
        evenSum.bindStorageRange(BINDING_ACCUMULATION, offset, bytes);
        oddSum.bindStorageRange(BINDING_ACCUMULATION_ODD, offset, bytes);
        resolved.bindStorageRange(BINDING_RESOLVED, offset, bytes);
        m_program.set("u_pixelCount", bands.size(b));
        gl::dispatch("output: resolve", m_program, uint64_t(bands.size(b)) * 3);
    }
}

}  // namespace pf
