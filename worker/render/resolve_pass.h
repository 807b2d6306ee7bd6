// Binds and dispatches shaders/render/resolve.comp: the image so far, the mean of all
// passes, (even sum + odd sum) / passes, in linear radiance (what EXR and the tiles
// take). Output stage 1 of the Renderer; CPU twin: resolveReference (output_reference.h).
//   in:  ACCUMULATION (even sum), ACCUMULATION_ODD (odd sum), 3 floats a pixel each
//   out: RESOLVED, 3 floats a pixel; all zero before the first pass
#pragma once

#include "render/image_bands.h"

#include <cstdint>

#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "gl/shader_library.h"

namespace pf {

class ImageResolve {
public:
    explicit ImageResolve(const gl::Defines& variant = {});

    void run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& resolved, uint32_t pixels,
             uint32_t passes);
    // The same, a band at a time (render/image_bands.h).
    void run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& resolved,
             const ImageBands& bands, uint32_t passes);

private:
    gl::ComputeProgram m_program;
};

}  // namespace pf
