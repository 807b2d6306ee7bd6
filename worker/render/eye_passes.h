// The eye-path wavefront of one progressive pass (Purcell et al. 2003, §2.4),
// breadth first: camera rays for a wave of pixels, then per bounce intersect → shade
// → shadow rays, with the queues compacted on the GPU between bounces, and finally
// the wave's radiance added to the image sums. The host issues a fixed sequence of
// dispatches per bounce and never reads a count back; empty bounces cost an empty
// indirect dispatch. What is made of the sums afterwards is the output stages' (one
// pass a class: resolve_pass.h, tonemap_pass.h, error_estimate_pass.h, tile_packer.h).
//
// Each method binds what its shader (shaders/render/<name>.comp) reads and writes and
// dispatches it; the scene buffers and frame block are bound by the Renderer.
#pragma once

#include <array>

#include <vector>

#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "gl/shader_library.h"
#include "render/first_hit_passes.h"
#include "render/image_bands.h"
#include "render/photon_maps.h"

namespace pf {

class EyePasses {
public:
    // `waveSize`: pixels traced at once; buffers are sized for it and for
    // `gatherRays` final-gather rays per pixel. `bands`: how the image's buffers are
    // split (image_bands.h); no wave may cross a band.
    EyePasses(uint32_t waveSize, uint32_t gatherRays, const gl::Defines& variant, const ImageBands& bands);

    uint32_t waveSize() const { return m_waveSize; }
    gl::Buffer& stats() { return m_stats; }

    // Traces one wave: pixels [firstPixel, firstPixel + count) of one pass, adding
    // into `sum` (the even or odd image sum).
    // `maps` are the photon-map estimates of this pass (none without photons).
    void traceWave(uint32_t firstPixel, uint32_t count, uint32_t maxDepth, const gl::Buffer& sum,
                   const std::vector<MapEstimate>& maps);
    size_t bytes() const;
    // The pass's camera connections (PhotonMaps::cameraSplat), added to each pixel by
    // accumulate; null: none.
    void setCameraSplat(const gl::Buffer* splat) { m_cameraSplat = splat; }
    // The render passes (first_hit_passes.h), fed each wave's camera rays after their first
    // intersect; null: none (the default, and the preview).
    void setFirstHitPasses(FirstHitPasses* passes) { m_firstHit = passes; }

private:
    void bindQueues(bool swapped) const;

    void estimate(const MapEstimate& e, uint32_t band);
    // The estimate program of one estimator (MapEstimate::estimator), compiled on first use.
    gl::ComputeProgram& estimateProgram(uint32_t estimator);

    uint32_t m_waveSize;
    ImageBands m_bands;
    uint32_t m_slotLayers;  // 1 + gather rays: radiance slots per pixel
    gl::Buffer m_rays[2], m_hits, m_shadowRays, m_estimates, m_queue, m_radiance, m_stats;
    gl::Defines m_variant;
    gl::ComputeProgram m_cameraRays, m_intersect, m_shade, m_queueDeferred, m_shadow, m_queueBounce,
        m_accumulate;
    std::array<gl::ComputeProgram, 3> m_estimators;  // by MapEstimate::estimator
    const gl::Buffer* m_cameraSplat = nullptr;
    FirstHitPasses* m_firstHit = nullptr;
};

}  // namespace pf
