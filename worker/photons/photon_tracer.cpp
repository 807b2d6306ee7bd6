#include "photons/photon_tracer.h"

#include <algorithm>
#include <cstddef>

#include "api/device_memory.h"
#include "gl/dispatch.h"
#include "common/log.h"
#include "gl/gpu_types.h"

namespace pf {
namespace {

// Photons one buffer may hold: 48 bytes each, 768 MiB (the memory plan counts it too).
using device_bytes::kMaxStoredPhotons;

// The inverse of photonOrderedBits() in photon_scatter.comp.
float fromOrderedBits(uint32_t u) {
    return gpu::bitsToFloat((u & 0x80000000u) ? (u & 0x7fffffffu) : ~u);
}

Bounds decodeBounds(const glm::uvec4& lo, const glm::uvec4& hi) {
    Bounds b;
    if (lo.x == 0xffffffffu) return b;  // nothing stored
    b.min = glm::vec3(fromOrderedBits(lo.x), fromOrderedBits(lo.y), fromOrderedBits(lo.z));
    b.max = glm::vec3(fromOrderedBits(hi.x), fromOrderedBits(hi.y), fromOrderedBits(hi.z));
    return b;
}

}  // namespace

PhotonTracer::PhotonTracer(uint32_t waveSize, uint32_t causticCapacity, uint32_t globalCapacity,
                           const gl::Defines& variant)
    : m_waveSize(waveSize),
      m_causticCapacity(0),
      m_globalCapacity(0),
      m_maxCapacity(0),
      m_rays{gl::Buffer(size_t(waveSize) * sizeof(gpu::GpuRay)),
             gl::Buffer(size_t(waveSize) * sizeof(gpu::GpuRay))},
      m_hits(size_t(waveSize) * sizeof(gpu::GpuHit)),
      m_queue(sizeof(gpu::GpuQueue)),
      m_stats(sizeof(gpu::GpuStats)),
      m_counters(sizeof(gpu::GpuPhotonCounters)),
      m_caustic(0),
      m_global(0),
      m_lightVertices(sizeof(gpu::GpuLightVertexCount)),
      m_emit("photons/emit_photons.comp", variant),
      m_intersect("render/intersect.comp", variant),
      m_scatter("photons/photon_scatter.comp", variant),
      m_queueBounce("render/queue_bounce.comp", variant) {
    // Allocated within the cap, as every later growth is: 4 stored photons an emitted
    // one at 40 million photons would be a 7.7 GB buffer, which no storage block binds
    // and Mesa refuses outright (GL_OUT_OF_MEMORY above 4 GiB).
    setMaxCapacity(kMaxStoredPhotons);
    reserve(causticCapacity, globalCapacity);
}

void PhotonTracer::setMaxCapacity(uint32_t photons) {
    GLint64 limit = 0;
    glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &limit);
    uint64_t cap = photons;
    if (limit > 0) cap = std::min<uint64_t>(cap, uint64_t(limit) / sizeof(gpu::GpuPhoton));
    m_maxCapacity = uint32_t(std::max<uint64_t>(cap, 1));
}

void PhotonTracer::reserve(uint32_t causticCapacity, uint32_t globalCapacity) {
    const uint32_t caustic = std::min(causticCapacity, m_maxCapacity);
    const uint32_t global = std::min(globalCapacity, m_maxCapacity);
    if (caustic > m_causticCapacity) {
        m_caustic = gl::Buffer(size_t(caustic) * sizeof(gpu::GpuPhoton));
        m_causticCapacity = caustic;
        allocateLightVertices();
    }
    if (global > m_globalCapacity) {
        m_global = gl::Buffer(size_t(global) * sizeof(gpu::GpuPhoton));
        m_globalCapacity = global;
    }
}

// One light vertex per caustic photon at most: the buffer follows the caustic capacity.
void PhotonTracer::allocateLightVertices() {
    m_lightVertices =
        gl::Buffer(sizeof(gpu::GpuLightVertexCount) + size_t(m_causticCapacity) * sizeof(gpu::GpuLightVertex));
}

void PhotonTracer::bindQueues(bool swapped) const {
    m_rays[swapped ? 1 : 0].bindStorage(BINDING_RAYS_IN);
    m_rays[swapped ? 0 : 1].bindStorage(BINDING_RAYS_OUT);
    m_hits.bindStorage(BINDING_HITS);
    m_queue.bindStorage(BINDING_QUEUE);
    m_stats.bindStorage(BINDING_STATS);
    m_counters.bindStorage(BINDING_PHOTON_COUNTERS);
    m_caustic.bindStorage(BINDING_CAUSTIC_PHOTONS);
    m_global.bindStorage(BINDING_GLOBAL_PHOTONS);
    m_lightVertices.bindStorage(BINDING_LIGHT_VERTICES);
}

void PhotonTracer::emitAndTrace(uint32_t photons, bool targeted, uint32_t storeMode,
                                const PhotonTraceOptions& options) {
    m_scatter.set("u_storeMode", storeMode);
    m_emit.set("u_photonsThisPass", float(photons));
    m_emit.set("u_targeted", targeted ? 1u : 0u);
    m_emit.set("u_target", options.target);
    m_emit.set("u_guidedLights", options.guidedLights);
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
    PhotonTraceResult r;
    for (uint32_t attempt = 0;; ++attempt) {
        r = traceOnce(options);
        r.retraces = attempt;
        // What the pass wanted to store: the counters count refused stores too.
        auto wanted = [](uint32_t stored, uint32_t dropped) { return uint64_t(stored) + dropped; };
        auto grown = [&](uint32_t capacity, uint64_t need) {
            return uint32_t(std::min<uint64_t>(m_maxCapacity, std::max<uint64_t>(capacity, need + need / 4 + 1024)));
        };
        const uint32_t global = r.globalDropped ? grown(m_globalCapacity, wanted(r.global, r.globalDropped))
                                                : m_globalCapacity;
        const uint32_t caustic = r.causticDropped ? grown(m_causticCapacity, wanted(r.caustic, r.causticDropped))
                                                  : m_causticCapacity;
        if (global == m_globalCapacity && caustic == m_causticCapacity) break;  // fits, or cannot grow
        log::info("PhotonTracer: photon buffers grow to " + std::to_string(global) + " global, " +
                  std::to_string(caustic) + " caustic photons; tracing the pass again");
        if (global != m_globalCapacity) m_global = gl::Buffer(size_t(global) * sizeof(gpu::GpuPhoton));
        const bool causticGrew = caustic != m_causticCapacity;
        if (causticGrew) m_caustic = gl::Buffer(size_t(caustic) * sizeof(gpu::GpuPhoton));
        m_globalCapacity = global;
        m_causticCapacity = caustic;
        if (causticGrew) allocateLightVertices();
    }
    if (r.globalDropped || r.causticDropped)
        log::warn("PhotonTracer: buffers at their limit of " + std::to_string(m_maxCapacity) + " photons dropped " +
                  std::to_string(r.globalDropped) + " global and " + std::to_string(r.causticDropped) +
                  " caustic photons this pass (the image is darker by their share)");
    return r;
}

PhotonTraceResult PhotonTracer::traceOnce(const PhotonTraceOptions& options) {
    gpu::GpuPhotonCounters empty{};
    empty.causticMin = empty.globalMin = glm::uvec4(0xffffffffu);
    m_counters.uploadValue(empty);
    m_stats.clear();
    m_scatter.set("u_separateCaustic", options.storeCaustic ? 1u : 0u);
    m_scatter.set("u_causticCapacity", options.storeCaustic ? m_causticCapacity : 0u);
    m_scatter.set("u_globalCapacity", m_globalCapacity);
    m_scatter.set("u_storeDirect", options.storeDirect ? 1u : 0u);
    m_scatter.set("u_maxBounces", options.maxBounces);
    m_lightVertices.uploadValue(gpu::GpuLightVertexCount{});
    m_scatter.set("u_lightVertices", options.lightVertices && options.storeCaustic ? m_causticCapacity : 0u);
    const bool targeted = options.storeCaustic && options.causticPhotons > 0;
    // Store modes of photon_scatter.comp: 0 all, 1 all but caustic, 2 caustic only.
    emitAndTrace(options.photons, false, targeted ? 1u : 0u, options);
    if (targeted) emitAndTrace(options.causticPhotons, true, 2u, options);

    // The read-backs of the photon pass (one wait): how many photons each map holds,
    // and how many rays the pass traced (the eye-sample schedule weighs that work).
    const auto c = m_counters.downloadOne<gpu::GpuPhotonCounters>();
    PhotonTraceResult r;
    r.rays = m_stats.downloadOne<gpu::GpuStats>().raysTraced;
    r.emitted = options.photons + (targeted ? options.causticPhotons : 0u);
    r.caustic = std::min(c.caustic, m_causticCapacity);
    r.global = std::min(c.global, m_globalCapacity);
    r.causticDropped = c.causticDropped;
    r.globalDropped = c.globalDropped;
    r.causticBounds = decodeBounds(c.causticMin, c.causticMax);
    r.globalBounds = decodeBounds(c.globalMin, c.globalMax);
    return r;
}

}  // namespace pf
