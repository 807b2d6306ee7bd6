// Binds and dispatches shaders/render/tonemap.comp: the display image (PNG previews and
// results) from the resolved radiance: exposure in stops, a tone curve, the sRGB
// transfer function, packed RGBA8 with alpha 255. A NaN pixel becomes black. Output
// stage 2 of the Renderer; CPU twin: toneMapReference (output_reference.h).
//   in:  RESOLVED, 3 floats a pixel
//   out: DISPLAY, one packUnorm4x8 uint a pixel (R in the low byte)
#pragma once

#include "render/image_bands.h"

#include <cstdint>

#include "api/setting_enums.h"
#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "gl/shader_library.h"

namespace pf {

// The tone curve is the setting's ToneCurve (api/setting_enums.h): its values are
// tonemap.comp's u_curve.
class ToneMap {
public:
    explicit ToneMap(const gl::Defines& variant = {});

    void run(const gl::Buffer& resolved, const gl::Buffer& display, uint32_t pixels, float exposure,
             ToneCurve curve);
    // The same, a band at a time (render/image_bands.h).
    void run(const gl::Buffer& resolved, const gl::Buffer& display, const ImageBands& bands, float exposure,
             ToneCurve curve);

private:
    gl::ComputeProgram m_program;
};

}  // namespace pf
