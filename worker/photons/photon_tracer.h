// Breadth-first photon tracing (Purcell et al. 2003, §2.1): photons leave the lights
// in waves; every bounce is one dispatch over all live photons (intersect, then
// scatter, which stores photons at diffuse hits and appends survivors), with the live
// queue compacted on the GPU between bounces. Stored photons land in two buffers,
// caustic and global, each later built into its own grid.
//
// The scene buffers and the frame block must be bound (GpuScene::bind) before trace().
#pragma once

#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "gl/shader_library.h"
#include "scene/scene.h"
#include "shared/photon_types.h"

namespace pf {

struct PhotonTraceResult {
    uint32_t emitted = 0;
    uint64_t rays = 0;             // photon rays intersected, all bounces (the work traced)
    uint32_t retraces = 0;         // times the pass was traced again after a buffer grew
    uint32_t caustic = 0;          // stored (at most the capacity)
    uint32_t global = 0;
    uint32_t causticDropped = 0;   // refused because the buffer was full
    uint32_t globalDropped = 0;
    // Boxes of the stored photons (empty when none): a map's grid spans only these.
    Bounds causticBounds, globalBounds;
};

struct PhotonTraceOptions {
    uint32_t photons = 0;         // emitted this pass
    uint32_t maxBounces = 16;
    bool storeDirect = false;     // keep first-hit photons (final gather reads them)
    // false: no caustic map; caustic photons are stored in the global buffer instead.
    bool storeCaustic = true;
    // Caustic photons emitted toward `target` (xyz centre, w radius: the bounding
    // sphere of the mirrors and glass) in a pass of their own; 0 takes the caustic
    // map from the regular photons instead.
    uint32_t causticPhotons = 0;
    glm::vec4 target{0.0f};
    // Lights that use their emission guides, the first ordinals of GpuLight.meta.w (the
    // table bound: EmissionGuide::bindForEmission); aimed photons use the guides after
    // the regular ones' (shared/emission_guide.h).
    uint32_t guidedLights = 0;
    // Keep each caustic photon stored on a Lambertian surface as a light vertex for its
    // connection to the camera (lightVertices(); photons/camera_connect.comp).
    bool lightVertices = false;
};

class PhotonTracer {
public:
    PhotonTracer(uint32_t waveSize, uint32_t causticCapacity, uint32_t globalCapacity,
                 const gl::Defines& variant);

    // Traces one pass. A buffer that overflows is grown to what the pass stored (with
    // a margin) and the pass traced again with the same random numbers, so the map is
    // exact; only a buffer at maxCapacity() drops photons, and the result counts them.
    PhotonTraceResult trace(const PhotonTraceOptions& options);
    // The most photons a buffer may grow to: the GPU's storage-block limit, and at
    // most `photons` (tests lower it to see drops reported).
    uint32_t maxCapacity() const { return m_maxCapacity; }
    // Grows the buffers to hold at least this many photons (up to maxCapacity()) before
    // a pass that will need them; never shrinks them.
    void reserve(uint32_t causticCapacity, uint32_t globalCapacity);
    void setMaxCapacity(uint32_t photons);

    const gl::Buffer& causticPhotons() const { return m_caustic; }
    const gl::Buffer& globalPhotons() const { return m_global; }
    // GpuLightVertexCount, then up to causticCapacity() GpuLightVertex of the last pass.
    const gl::Buffer& lightVertices() const { return m_lightVertices; }
    uint32_t causticCapacity() const { return m_causticCapacity; }
    uint32_t globalCapacity() const { return m_globalCapacity; }

private:
    void bindQueues(bool swapped) const;
    // One emission: `photons` from the lights (aimed at options.target when targeted),
    // storing what `storeMode` says (photon_scatter.comp).
    void emitAndTrace(uint32_t photons, bool targeted, uint32_t storeMode, const PhotonTraceOptions& options);
    PhotonTraceResult traceOnce(const PhotonTraceOptions& options);

    uint32_t m_waveSize, m_causticCapacity, m_globalCapacity, m_maxCapacity;
    gl::Buffer m_rays[2], m_hits, m_queue, m_stats, m_counters, m_caustic, m_global, m_lightVertices;
    void allocateLightVertices();
    gl::ComputeProgram m_emit, m_intersect, m_scatter, m_queueBounce;
};

}  // namespace pf
