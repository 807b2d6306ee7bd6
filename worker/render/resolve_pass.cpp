#include "render/resolve_pass.h"

#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

ImageResolve::ImageResolve(const gl::Defines& variant) : m_program("render/resolve.comp", variant) {}

void ImageResolve::run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& resolved,
                       uint32_t pixels, uint32_t passes) {
    evenSum.bindStorage(BINDING_ACCUMULATION);
    oddSum.bindStorage(BINDING_ACCUMULATION_ODD);
    resolved.bindStorage(BINDING_RESOLVED);
    m_program.set("u_pixelCount", pixels);
    m_program.set("u_passes", passes);
    gl::dispatch("output: resolve", m_program, uint64_t(pixels) * 3);
}

}  // namespace pf
