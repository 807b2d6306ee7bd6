// Binds and dispatches shaders/render/error_estimate.comp and error_reduce.comp: the
// reference-free relMSE estimate of the image so far from its even and odd sums,
//   mean over pixels and channels of (E - O)^2 / (4 (M^2 + 0.01)),
// E, O the even and odd means, M the mean of all passes (the shaders say why). It
// measures variance only, not a photon map's bias. Output stage 3 of the Renderer; CPU
// twin: errorEstimateReference (output_reference.h).
//   step 1 (error_estimate.comp): one partial sum per work group into `scratch`
//   step 2 (error_reduce.comp):   one group sums them into `result`, read back
#pragma once

#include "render/image_bands.h"

#include <cstddef>
#include <cstdint>

#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "gl/shader_library.h"

namespace pf {

class ErrorEstimate {
public:
    explicit ErrorEstimate(const gl::Defines& variant = {});

    // The bytes `scratch` must hold for `pixels`: one float per work group. `result`
    // must hold one uint. 0 when either pass count is 0.
    static size_t scratchBytes(uint32_t pixels);
    static size_t scratchBytes(const ImageBands& bands);
    float run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& scratch,
              const gl::Buffer& result, uint32_t pixels, uint32_t evenPasses, uint32_t oddPasses);
    // The same, step 1 a band at a time (render/image_bands.h).
    float run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& scratch,
              const gl::Buffer& result, const ImageBands& bands, uint32_t evenPasses, uint32_t oddPasses);

private:
    gl::ComputeProgram m_partials, m_reduce;
};

}  // namespace pf
