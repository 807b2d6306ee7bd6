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
#include "shared/photon_types.h"

namespace pf {

struct PhotonTraceResult {
    uint32_t emitted = 0;
    uint32_t caustic = 0;          // stored (at most the capacity)
    uint32_t global = 0;
    uint32_t causticDropped = 0;   // refused because the buffer was full
    uint32_t globalDropped = 0;
};

struct PhotonTraceOptions {
    uint32_t photons = 0;         // emitted this pass
    uint32_t maxBounces = 16;
    bool storeDirect = false;     // keep first-hit photons (final gather reads them)
    bool storeCaustic = true;     // false: the scene has no mirror or glass
    // Caustic photons emitted toward `target` (xyz centre, w radius: the bounding
    // sphere of the mirrors and glass) in a pass of their own; 0 takes the caustic
    // map from the regular photons instead.
    uint32_t causticPhotons = 0;
    glm::vec4 target{0.0f};
};

class PhotonTracer {
public:
    PhotonTracer(uint32_t waveSize, uint32_t causticCapacity, uint32_t globalCapacity,
                 const gl::Defines& variant);

    PhotonTraceResult trace(const PhotonTraceOptions& options);

    const gl::Buffer& causticPhotons() const { return m_caustic; }
    const gl::Buffer& globalPhotons() const { return m_global; }
    uint32_t causticCapacity() const { return m_causticCapacity; }
    uint32_t globalCapacity() const { return m_globalCapacity; }

private:
    void bindQueues(bool swapped) const;
    // One emission: `photons` from the lights (aimed at options.target when targeted),
    // storing what `storeMode` says (photon_scatter.comp).
    void emitAndTrace(uint32_t photons, bool targeted, uint32_t storeMode, const PhotonTraceOptions& options);

    uint32_t m_waveSize, m_causticCapacity, m_globalCapacity;
    gl::Buffer m_rays[2], m_hits, m_queue, m_stats, m_counters, m_caustic, m_global;
    gl::ComputeProgram m_emit, m_intersect, m_scatter, m_queueBounce;
};

}  // namespace pf
