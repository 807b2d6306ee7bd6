#include "render/error_estimate_pass.h"

#include <algorithm>

#include "common/check.h"
#include "gl/dispatch.h"
#include "gl/gpu_types.h"
#include "shared/bindings.h"

namespace pf {

ErrorEstimate::ErrorEstimate(const gl::Defines& variant)
    : m_partials("render/error_estimate.comp", variant), m_reduce("render/error_reduce.comp", variant) {}

size_t ErrorEstimate::scratchBytes(uint32_t pixels) {
    return scratchBytes(ImageBands(pixels, pixels));
}

size_t ErrorEstimate::scratchBytes(const ImageBands& bands) {
    size_t groups = 0;
    for (uint32_t b = 0; b < bands.count(); ++b) {
        const gl::Groups g = gl::groupsFor(bands.size(b));
        groups += size_t(g.x) * g.y * g.z;
    }
    return groups * sizeof(float);
}

float ErrorEstimate::run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& scratch,
                         const gl::Buffer& result, uint32_t pixels, uint32_t evenPasses, uint32_t oddPasses) {
    return run(evenSum, oddSum, scratch, result, ImageBands(pixels, pixels), evenPasses, oddPasses);
}

float ErrorEstimate::run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& scratch,
                         const gl::Buffer& result, const ImageBands& bands, uint32_t evenPasses,
                         uint32_t oddPasses) {
    const size_t partialBytes = scratchBytes(bands);
    PF_CHECK(scratch.size() >= partialBytes);
    PF_CHECK(result.size() >= sizeof(uint32_t));
    // The partials are a prefix of `scratch` (far smaller than the image).
    scratch.bindStorageRange(BINDING_RESOLVED, 0, std::max<size_t>(partialBytes, 16));
    m_partials.set("u_evenPasses", evenPasses);
    m_partials.set("u_oddPasses", oddPasses);
    uint32_t partials = 0;
    for (uint32_t b = 0; b < bands.count(); ++b) {
        const size_t offset = size_t(bands.first(b)) * 3 * sizeof(float);
        const size_t bytes = std::max<size_t>(size_t(bands.size(b)) * 3 * sizeof(float), 16);
        evenSum.bindStorageRange(BINDING_ACCUMULATION, offset, bytes);
        oddSum.bindStorageRange(BINDING_ACCUMULATION_ODD, offset, bytes);
        m_partials.set("u_pixelCount", bands.size(b));
        m_partials.set("u_firstPartial", partials);
        gl::dispatch("output: error estimate", m_partials, bands.size(b));
        const gl::Groups g = gl::groupsFor(bands.size(b));
        partials += g.x * g.y * g.z;
    }
    result.bindStorageRange(BINDING_DISPLAY, 0, 16);
    m_reduce.set("u_partialCount", partials);
    m_reduce.set("u_pixelCount", bands.pixels());
    gl::dispatch("output: error estimate", m_reduce, WORKGROUP_SIZE);
    return gpu::bitsToFloat(result.downloadOne<uint32_t>());
}

}  // namespace pf
