#include "render/eye_passes.h"

#include <cstddef>

#include "gl/dispatch.h"
#include "gl/gpu_types.h"

namespace pf {

EyePasses::EyePasses(uint32_t waveSize, const gl::Defines& variant)
    : m_waveSize(waveSize),
      m_rays{gl::Buffer(size_t(waveSize) * sizeof(gpu::GpuRay)),
             gl::Buffer(size_t(waveSize) * sizeof(gpu::GpuRay))},
      m_hits(size_t(waveSize) * sizeof(gpu::GpuHit)),
      m_shadowRays(size_t(waveSize) * sizeof(gpu::GpuShadowRay)),
      m_queue(sizeof(gpu::GpuQueue)),
      m_radiance(size_t(waveSize) * sizeof(glm::vec4)),
      m_stats(sizeof(gpu::GpuStats)),
      m_cameraRays("render/camera_rays.comp", variant),
      m_intersect("render/intersect.comp", variant),
      m_shade("render/shade.comp", variant),
      m_queueShadow("render/queue_shadow.comp", variant),
      m_shadow("render/shadow.comp", variant),
      m_queueBounce("render/queue_bounce.comp", variant),
      m_accumulate("render/accumulate.comp", variant),
      m_resolve("render/resolve.comp", variant),
      m_tonemap("render/tonemap.comp", variant) {}

void EyePasses::bindQueues(bool swapped) const {
    m_rays[swapped ? 1 : 0].bindStorage(BINDING_RAYS_IN);
    m_rays[swapped ? 0 : 1].bindStorage(BINDING_RAYS_OUT);
    m_hits.bindStorage(BINDING_HITS);
    m_shadowRays.bindStorage(BINDING_SHADOW_RAYS);
    m_queue.bindStorage(BINDING_QUEUE);
    m_radiance.bindStorage(BINDING_PASS_RADIANCE);
    m_stats.bindStorage(BINDING_STATS);
}

void EyePasses::traceWave(uint32_t firstPixel, uint32_t count, uint32_t maxDepth,
                          const gl::Buffer& sum) {
    bindQueues(false);
    gpu::GpuQueue queue{};
    queue.rayCount = count;
    const gl::Groups g = gl::groupsFor(count);
    queue.rayDispatch = glm::uvec4(g.x, g.y, g.z, 0);
    queue.shadowDispatch = glm::uvec4(0, 1, 1, 0);
    m_queue.upload(queue);

    m_cameraRays.set("u_firstPixel", firstPixel);
    m_cameraRays.set("u_pathCount", count);
    gl::dispatch("render: camera rays", m_cameraRays, count);

    for (uint32_t depth = 0; depth < maxDepth; ++depth) {
        bindQueues(depth % 2 == 1);
        gl::dispatchIndirect("render: intersect", m_intersect, m_queue, offsetof(gpu::GpuQueue, rayDispatch));
        gl::dispatchIndirect("render: shade", m_shade, m_queue, offsetof(gpu::GpuQueue, rayDispatch));
        gl::dispatch("render: queue", m_queueShadow, 1);
        gl::dispatchIndirect("render: shadow rays", m_shadow, m_queue,
                             offsetof(gpu::GpuQueue, shadowDispatch));
        gl::dispatch("render: queue", m_queueBounce, 1);
    }

    sum.bindStorage(BINDING_ACCUMULATION);
    m_accumulate.set("u_firstPixel", firstPixel);
    m_accumulate.set("u_pathCount", count);
    gl::dispatch("render: accumulate", m_accumulate, count);
}

void EyePasses::resolve(const gl::Buffer& evenSum, const gl::Buffer& oddSum, const gl::Buffer& resolved,
                        uint32_t pixels, uint32_t passes) {
    evenSum.bindStorage(BINDING_ACCUMULATION);
    oddSum.bindStorage(BINDING_ACCUMULATION_ODD);
    resolved.bindStorage(BINDING_RESOLVED);
    m_resolve.set("u_pixelCount", pixels);
    m_resolve.set("u_passes", passes);
    gl::dispatch("output: resolve", m_resolve, uint64_t(pixels) * 3);
}

void EyePasses::tonemap(const gl::Buffer& resolved, const gl::Buffer& display, uint32_t pixels,
                        float exposure, uint32_t curve) {
    resolved.bindStorage(BINDING_RESOLVED);
    display.bindStorage(BINDING_DISPLAY);
    m_tonemap.set("u_pixelCount", pixels);
    m_tonemap.set("u_exposure", exposure);
    m_tonemap.set("u_curve", curve);
    gl::dispatch("output: tonemap", m_tonemap, pixels);
}

size_t EyePasses::bytes() const {
    return m_rays[0].size() * 2 + m_hits.size() + m_shadowRays.size() + m_radiance.size();
}

}  // namespace pf
