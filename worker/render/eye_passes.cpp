#include "render/eye_passes.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "common/check.h"
#include "gl/dispatch.h"
#include "gl/gpu_types.h"

namespace pf {

EyePasses::EyePasses(uint32_t waveSize, uint32_t gatherRays, const gl::Defines& variant, const ImageBands& bands)
    : m_waveSize(waveSize),
      m_bands(bands),
      m_slotLayers(1 + gatherRays),
      // A bounce holds at most one continuing ray per pixel, or its gather rays.
      m_rays{gl::Buffer(size_t(waveSize) * m_slotLayers * sizeof(gpu::GpuRay)),
             gl::Buffer(size_t(waveSize) * m_slotLayers * sizeof(gpu::GpuRay))},
      m_hits(size_t(waveSize) * m_slotLayers * sizeof(gpu::GpuHit)),
      m_shadowRays(size_t(waveSize) * m_slotLayers * sizeof(gpu::GpuShadowRay)),
      m_estimates(size_t(waveSize) * m_slotLayers * sizeof(gpu::GpuEstimateQuery)),
      m_queue(sizeof(gpu::GpuQueue)),
      m_radiance(size_t(waveSize) * m_slotLayers * sizeof(glm::vec4)),
      m_stats(sizeof(gpu::GpuStats)),
      m_variant(variant),
      m_cameraRays("render/camera_rays.comp", variant),
      m_intersect("render/intersect.comp", variant),
      m_shade("render/shade.comp", variant),
      m_queueDeferred("render/queue_deferred.comp", variant),
      m_shadow("render/shadow.comp", variant),
      m_queueBounce("render/queue_bounce.comp", variant),
      m_accumulate("render/accumulate.comp", variant) {}

void EyePasses::bindQueues(bool swapped) const {
    m_rays[swapped ? 1 : 0].bindStorage(BINDING_RAYS_IN);
    m_rays[swapped ? 0 : 1].bindStorage(BINDING_RAYS_OUT);
    m_hits.bindStorage(BINDING_HITS);
    m_shadowRays.bindStorage(BINDING_SHADOW_RAYS);
    m_estimates.bindStorage(BINDING_ESTIMATE_QUERIES);
    m_queue.bindStorage(BINDING_QUEUE);
    m_radiance.bindStorage(BINDING_PASS_RADIANCE);
    m_stats.bindStorage(BINDING_STATS);
}

gl::ComputeProgram& EyePasses::estimateProgram(uint32_t estimator) {
    if (estimator >= m_estimators.size())
        throw std::logic_error("EyePasses: no estimator " + std::to_string(estimator));
    gl::ComputeProgram& program = m_estimators[estimator];
    if (!program) {
        gl::Defines defines = m_variant;
        defines.emplace_back("ESTIMATOR", std::to_string(estimator) + "u");
        program = gl::ComputeProgram("render/estimate.comp", defines);
    }
    return program;
}

void EyePasses::estimate(const MapEstimate& e, uint32_t band) {
    e.map->bind();
    gl::ComputeProgram& program = estimateProgram(e.estimator);
    program.set("u_mapBit", e.bit);
    program.set("u_k", e.k);
    program.set("u_radius", e.radius);
    program.set("u_coneFilter", e.coneFilter ? 1u : 0u);
    // The band's statistics: [map][layer][pixel] of its pixels (image_bands.h).
    const uint32_t n = m_bands.size(band);
    const size_t entryBytes = 2 * size_t(m_slotLayers) * sizeof(gpu::GpuSppmPixel);
    if (e.sppmPixels->size() >= size_t(m_bands.pixels()) * entryBytes && n > 0)
        e.sppmPixels->bindStorageRange(BINDING_SPPM_PIXELS, m_bands.first(band) * entryBytes, n * entryBytes);
    else
        e.sppmPixels->bindStorage(BINDING_SPPM_PIXELS);  // no SPPM: a placeholder
    e.sppmRadii->bindStorage(BINDING_SPPM_RADII);
    program.set("u_radiusBase", e.radiusBase);
    program.set("u_sppmBase", e.sppmMap * m_slotLayers * n);
    program.set("u_pixelCount", n);
    program.set("u_firstPixel", m_bands.first(band));
    program.set("u_alpha", e.alpha);
    program.set("u_radiusCap", e.radiusCap);
    program.set("u_markView", e.markView ? 1u : 0u);
    program.set("u_cameraConnections", e.cameraConnections);
    gl::dispatchIndirect(e.bit == ESTIMATE_CAUSTIC ? "render: estimate caustic" : "render: estimate global",
                         program, m_queue, offsetof(gpu::GpuQueue, estimateDispatch));
}

void EyePasses::traceWave(uint32_t firstPixel, uint32_t count, uint32_t maxDepth, const gl::Buffer& sum,
                          const std::vector<MapEstimate>& maps) {
    const uint32_t band = m_bands.bandOf(firstPixel);
    PF_CHECK(count == 0 || m_bands.bandOf(firstPixel + count - 1) == band);
    bindQueues(false);
    gpu::GpuQueue queue{};
    queue.rayCount = count;
    const gl::Groups g = gl::groupsFor(count);
    queue.rayDispatch = glm::uvec4(g.x, g.y, g.z, 0);
    queue.shadowDispatch = glm::uvec4(0, 1, 1, 0);
    queue.estimateDispatch = glm::uvec4(0, 1, 1, 0);
    m_queue.uploadValue(queue);

    m_cameraRays.set("u_firstPixel", firstPixel);
    m_cameraRays.set("u_pathCount", count);
    m_cameraRays.set("u_slotLayers", m_slotLayers);
    m_cameraRays.set("u_waveSize", m_waveSize);
    m_shade.set("u_waveSize", m_waveSize);
    // Shade traces each query's cover once, as far as the widest gather that stops
    // under covers (SPPM's per-pixel radii do not).
    float coverRadius = 0.0f;
    for (const MapEstimate& e : maps)
        if (e.estimator != kEstimatorSppm) coverRadius = std::max(coverRadius, e.radius);
    m_shade.set("u_coverRadius", coverRadius);
    // ... and the walls beside it as far as the widest gather of any map (SPPM: its cap,
    // else its seed's limit), lib/gather_walls.glsl.
    float wallRadius = 0.0f;
    for (const MapEstimate& e : maps)
        wallRadius = std::max(wallRadius, e.estimator == kEstimatorSppm && e.radiusCap > 0 ? e.radiusCap : e.radius);
    m_shade.set("u_wallRadius", wallRadius);
    gl::dispatch("render: camera rays", m_cameraRays, count);

    for (uint32_t depth = 0; depth < maxDepth; ++depth) {
        bindQueues(depth % 2 == 1);
        gl::dispatchIndirect("render: intersect", m_intersect, m_queue, offsetof(gpu::GpuQueue, rayDispatch));
        if (m_firstHit) m_firstHit->add(firstPixel, depth, m_waveSize, m_queue);  // the rays and their hits
        gl::dispatchIndirect("render: shade", m_shade, m_queue, offsetof(gpu::GpuQueue, rayDispatch));
        gl::dispatch("render: queue", m_queueDeferred, 1);
        gl::dispatchIndirect("render: shadow rays", m_shadow, m_queue,
                             offsetof(gpu::GpuQueue, shadowDispatch));
        for (const MapEstimate& e : maps) estimate(e, band);
        gl::dispatch("render: queue", m_queueBounce, 1);
    }

    // The band's range of the sum; the shader's pixel indices are the band's own.
    sum.bindStorageRange(BINDING_ACCUMULATION, size_t(m_bands.first(band)) * 3 * sizeof(float),
                         std::max<size_t>(size_t(m_bands.size(band)) * 3 * sizeof(float), 16));
    m_accumulate.set("u_firstPixel", firstPixel - m_bands.first(band));
    m_accumulate.set("u_pathCount", count);
    m_accumulate.set("u_slotLayers", m_slotLayers);
    m_accumulate.set("u_waveSize", m_waveSize);
    m_accumulate.set("u_cameraSplat", m_cameraSplat ? 1u : 0u);
    const size_t splatBytes = CAMERA_SPLAT_WORDS * sizeof(uint32_t);
    if (m_cameraSplat)  // the band's range, as for the sum
        m_cameraSplat->bindStorageRange(BINDING_CAMERA_SPLAT, size_t(m_bands.first(band)) * splatBytes,
                                        std::max<size_t>(size_t(m_bands.size(band)) * splatBytes, 16));
    else
        m_stats.bindStorage(BINDING_CAMERA_SPLAT);  // a placeholder, unread
    gl::dispatch("render: accumulate", m_accumulate, count);
}

size_t EyePasses::bytes() const {
    return m_rays[0].size() * 2 + m_hits.size() + m_shadowRays.size() + m_estimates.size() +
           m_radiance.size();
}

}  // namespace pf
