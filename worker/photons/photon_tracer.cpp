#include "photons/photon_tracer.h"

#include <algorithm>
#include <cstddef>

#include "gl/dispatch.h"
#include "gl/gpu_types.h"

namespace pf {

PhotonTracer::PhotonTracer(uint32_t waveSize, uint32_t causticCapacity, uint32_t globalCapacity,
                           const gl::Defines& variant)
    : m_waveSize(waveSize),
      m_causticCapacity(causticCapacity),
      m_globalCapacity(globalCapacity),
      m_rays{gl::Buffer(size_t(waveSize) * sizeof(gpu::GpuRay)),
             gl::Buffer(size_t(waveSize) * sizeof(gpu::GpuRay))},
      m_hits(size_t(waveSize) * sizeof(gpu::GpuHit)),
      m_queue(sizeof(gpu::GpuQueue)),
      m_stats(sizeof(gpu::GpuStats)),
      m_counters(sizeof(gpu::GpuPhotonCounters)),
      m_caustic(size_t(causticCapacity) * sizeof(gpu::GpuPhoton)),
      m_global(size_t(globalCapacity) * sizeof(gpu::GpuPhoton)),
      m_emit("photons/emit_photons.comp", variant),
      m_intersect("render/intersect.comp", variant),
      m_scatter("photons/photon_scatter.comp", variant),
      m_queueBounce("render/queue_bounce.comp", variant) {}

void PhotonTracer::bindQueues(bool swapped) const {
    m_rays[swapped ? 1 : 0].bindStorage(BINDING_RAYS_IN);
    m_rays[swapped ? 0 : 1].bindStorage(BINDING_RAYS_OUT);
    m_hits.bindStorage(BINDING_HITS);
    m_queue.bindStorage(BINDING_QUEUE);
    m_stats.bindStorage(BINDING_STATS);
    m_counters.bindStorage(BINDING_PHOTON_COUNTERS);
    m_caustic.bindStorage(BINDING_CAUSTIC_PHOTONS);
    m_global.bindStorage(BINDING_GLOBAL_PHOTONS);
}

void PhotonTracer::emitAndTrace(uint32_t photons, bool targeted, uint32_t storeMode,
                                const PhotonTraceOptions& options) {
    m_scatter.set("u_storeMode", storeMode);
    m_emit.set("u_photonsThisPass", float(photons));
    m_emit.set("u_targeted", targeted ? 1u : 0u);
    m_emit.set("u_target", options.target);
    for (uint32_t first = 0; first < photons; first += m_waveSize) {
        const uint32_t count = std::min(m_waveSize, photons - first);
        bindQueues(false);
        gpu::GpuQueue queue{};
        queue.rayCount = count;
        const gl::Groups g = gl::groupsFor(count);
        queue.rayDispatch = glm::uvec4(g.x, g.y, g.z, 0);
        m_queue.uploadValue(queue);
        m_emit.set("u_firstPhoton", first);
        m_emit.set("u_waveCount", count);
        gl::dispatch(targeted ? "photons: emit caustic" : "photons: emit", m_emit, count);
        for (uint32_t bounce = 0; bounce < options.maxBounces; ++bounce) {
            bindQueues(bounce % 2 == 1);
            gl::dispatchIndirect("photons: intersect", m_intersect, m_queue,
                                 offsetof(gpu::GpuQueue, rayDispatch));
            gl::dispatchIndirect("photons: scatter", m_scatter, m_queue, offsetof(gpu::GpuQueue, rayDispatch));
            gl::dispatch("photons: queue", m_queueBounce, 1);
        }
    }
}

PhotonTraceResult PhotonTracer::trace(const PhotonTraceOptions& options) {
    m_counters.clear();
    m_scatter.set("u_causticCapacity", options.storeCaustic ? m_causticCapacity : 0u);
    m_scatter.set("u_globalCapacity", m_globalCapacity);
    m_scatter.set("u_storeDirect", options.storeDirect ? 1u : 0u);
    m_scatter.set("u_maxBounces", options.maxBounces);
    const bool targeted = options.storeCaustic && options.causticPhotons > 0;
    // Store modes of photon_scatter.comp: 0 all, 1 all but caustic, 2 caustic only.
    emitAndTrace(options.photons, false, targeted ? 1u : 0u, options);
    if (targeted) emitAndTrace(options.causticPhotons, true, 2u, options);

    // The one read-back of the photon pass: how many photons each map holds.
    const auto c = m_counters.downloadOne<gpu::GpuPhotonCounters>();
    PhotonTraceResult r;
    r.emitted = options.photons + (targeted ? options.causticPhotons : 0u);
    r.caustic = std::min(c.caustic, m_causticCapacity);
    r.global = std::min(c.global, m_globalCapacity);
    r.causticDropped = c.causticDropped;
    r.globalDropped = c.globalDropped;
    if (!options.storeCaustic) r.causticDropped = 0;  // not wanted, not dropped
    return r;
}

}  // namespace pf
