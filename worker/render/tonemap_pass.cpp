#include "render/tonemap_pass.h"

#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

ToneMap::ToneMap(const gl::Defines& variant) : m_program("render/tonemap.comp", variant) {}

void ToneMap::run(const gl::Buffer& resolved, const gl::Buffer& display, uint32_t pixels, float exposure,
                  ToneCurve curve) {
    resolved.bindStorage(BINDING_RESOLVED);
    display.bindStorage(BINDING_DISPLAY);
    m_program.set("u_pixelCount", pixels);
    m_program.set("u_exposure", exposure);
    m_program.set("u_curve", uint32_t(curve));
    gl::dispatch("output: tonemap", m_program, pixels);
}

}  // namespace pf
