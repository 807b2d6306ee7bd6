#include "render/error_estimate_pass.h"

#include "common/check.h"
#include "gl/dispatch.h"
#include "gl/gpu_types.h"
#include "shared/bindings.h"

namespace pf {

ErrorEstimate::ErrorEstimate(const gl::Defines& variant)
    : m_partials("render/error_estimate.comp", variant), m_reduce("render/error_reduce.comp", variant) {}

size_t ErrorEstimate::scratchBytes(uint32_t pixels) {
    const gl::Groups g = gl::groupsFor(pixels);
    return size_t(g.x) * g.y * g.z * sizeof(float);
}

float ErrorEstimate::run(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& scratch,
                         const gl::Buffer& result, uint32_t pixels, uint32_t evenPasses, uint32_t oddPasses) {
    PF_CHECK(scratch.size() >= scratchBytes(pixels));
    PF_CHECK(result.size() >= sizeof(uint32_t));
    evenSum.bindStorage(BINDING_ACCUMULATION);
    oddSum.bindStorage(BINDING_ACCUMULATION_ODD);
    scratch.bindStorage(BINDING_RESOLVED);
    result.bindStorage(BINDING_DISPLAY);
    m_partials.set("u_pixelCount", pixels);
    m_partials.set("u_evenPasses", evenPasses);
    m_partials.set("u_oddPasses", oddPasses);
    gl::dispatch("output: error estimate", m_partials, pixels);
    const gl::Groups g = gl::groupsFor(pixels);
    m_reduce.set("u_partialCount", g.x * g.y);
    m_reduce.set("u_pixelCount", pixels);
    gl::dispatch("output: error estimate", m_reduce, WORKGROUP_SIZE);
    return gpu::bitsToFloat(result.downloadOne<uint32_t>());
}

}  // namespace pf
