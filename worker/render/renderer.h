// Progressive rendering of one scene on the current GL context: loads the scene onto
// the GPU once, then each renderPass() adds one sample per pixel to the image sums.
// The image can be resolved (linear EXR) or tone-mapped (PNG) at any pass: the eye
// passes (eye_passes.h) add to the sums, the output stages (ImageResolve, ToneMap,
// ErrorEstimate; TilePacker in the worker) read them.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bvh/bvh.h"
#include "gl/buffer.h"
#include "gl/dispatch.h"
#include "image/image.h"
#include "render/device_memory.h"
#include "render/image_bands.h"
#include "render/error_estimate_pass.h"
#include "render/eye_passes.h"
#include "render/eye_sample_schedule.h"
#include "render/first_hit_passes.h"
#include "render/gpu_scene.h"
#include "render/photon_maps.h"
#include "render/render_plan.h"
#include "render/resolve_pass.h"
#include "render/scene_packing.h"
#include "render/tonemap_pass.h"
#include "api/render_settings.h"
#include "scene/scene.h"

namespace pf {

struct RenderStats {
    int passes = 0;
    std::map<std::string, gl::StageTime> stages;  // GPU time per named stage
    std::string stageClock;                       // how stages were timed
    uint64_t eyeRays = 0;
    uint64_t shadowRays = 0;
    uint64_t nonFiniteSamples = 0;
    // Photon-map searches that spent a budget (KNN_MAX_EXAMINED, KNN_MAX_CELLS or
    // llvmpipe's loop cap) and returned a partial estimate, all passes and maps.
    uint64_t truncatedSearches = 0;
    // Caustic-map estimates that found light, all passes (render/photon_budget.h).
    uint64_t causticEstimatesLit = 0;
    double bvhBuildSeconds = 0;
    double uploadSeconds = 0;
    size_t gpuBytes = 0;
    double deviceBytesPerTriangle = 0;  // triangles, shading, vertices, BVH nodes (scene_packing.h)
    size_t plannedDeviceBytes = 0;      // what the memory plan said the render needs (device_memory.h)
    // Photon mapping (zero when the render uses no photons).
    uint64_t photonsEmitted = 0;
    uint64_t photonsStored = 0;     // caustic + global, all passes
    uint64_t photonsDropped = 0;    // full buffers and stencil overflow, all passes
    PhotonPassStats lastPhotonPass;
    // Photon maps built, and eye samples the current one serves (eye_sample_schedule.h).
    uint32_t photonPasses = 0;
    uint32_t eyeSamplesPerMap = 0;
    double photonWorkPerPhoton = 0;  // the schedule's measure (0 before the first pass)
};

// The accumulation state of a render: enough to resume it elsewhere. The sums are
// linear RGB floats per pixel (width * height * 3), even and odd passes apart.
struct Checkpoint {
    int width = 0, height = 0;
    int passes = 0;
    float photonRadius = 0;  // the photon maps' first-pass radius (0 without photons)
    // The eye-sample schedule's measure of the first pass (eye_sample_schedule.h), so a
    // resumed render keeps each map for as many samples as the uninterrupted one;
    // 0: unknown (a version-3 checkpoint), every map then serves one sample.
    float photonWorkPerPhoton = 0;
    std::vector<float> evenSum, oddSum;
    // SPPM's per-pixel statistics (GpuSppmPixel, 8 floats each; empty without SPPM).
    // Restored, the radii continue where they were; without them (an older or
    // very large checkpoint) every pixel reseeds its radius, and the image stays
    // consistent. The wire format (api/checkpoint.h, version 3) carries them.
    std::vector<float> sppmPixels;
};

class Renderer {
public:
    Renderer(const Scene& scene, const RenderSettings& settings);
    ~Renderer();

    void renderPass();
    // renderPass() that asks `interrupted` between parts of the image (each eye wave in
    // `checks` parts; an interactive view checks for a newer camera) and, when it answers true, leaves
    // the pass unfinished and returns false: the pass counts nothing, the photon map it
    // read serves on, and the sums hold a part of a sample, so setCamera() must come
    // next (renderPass() refuses until it has). On a GPU the check runs as the parts are
    // queued, which is what stops the rest from being queued.
    bool renderPassUnless(const std::function<bool()>& interrupted, uint32_t checks);
    // Eye passes accumulated for the current camera (the image's sample count).
    int passes() const { return m_passes; }
    // Photon passes of the render (maps traced; one rebuilt after a restore counts
    // once), whatever the camera did. Each serves one or more eye passes.
    int photonPasses() const { return int(m_nextPhotonPass); }

    // Interactive preview (issue 15): looks from `camera` at the scene already on the
    // GPU. Restarts the eye accumulation only: the even/odd sums, the eye pass count and
    // SPPM's per-pixel statistics (camera-dependent: each pixel's radius and flux belong
    // to the surface point it sees). The BVH, the scene buffers, the shaders and the
    // photon maps stay: the next pass estimates from the maps already built, tracing no
    // photon (a fast first frame), and the passes after it follow the eye-sample
    // schedule on with the photon pass count they had, so PPPM's radius keeps shrinking
    // across moves. A checkpoint holds
    // one camera's sums; the camera is the settings' again only if set so.
    void setCamera(const Camera& camera);
    // The coarse first frame after a move: one sample per pixel at 1/factor of the
    // resolution each way, estimated from the photon maps on the GPU (none traced),
    // each sample filling its factor x factor block of the full-size image. Not part of
    // the accumulation: the sums and SPPM's statistics are as setCamera() left them.
    // Needs photon maps when the render uses photons (a pass first); SettingsError else.
    Image preview(int factor);
    // The surface point under pixel (x, y) of the current camera (the ray through the
    // pixel's centre, on the CPU over the same BVH), in the render frame; none on a
    // miss or outside the image.
    std::optional<glm::vec3> pick(double x, double y) const;

    // Mean of the passes so far, linear radiance, with the render passes asked for as
    // its layers (RenderSettings::renderPasses, first_hit_passes.h).
    Image image();
    DisplayImage displayImage();  // tone-mapped sRGB with the settings' exposure
    // The mean resolved on the device (width * height * 3 floats, what image() reads
    // back), for GPU consumers such as the tile packer; valid until the next call.
    const gl::Buffer& resolvedMean();
    RenderStats stats();          // waits for the GPU
    // Downloads the sums (one read-back); restoring continues with pass `passes`,
    // so a resumed render draws the same random numbers it would have drawn.
    Checkpoint checkpoint();
    void restore(const Checkpoint& checkpoint);  // SettingsError when the size differs
    // Reference-free relMSE of image() from the even/odd passes; NaN before 2 passes.
    float errorEstimate();
    const SceneFeatures& features() const { return m_packed.features; }
    const Camera& camera() const { return m_camera; }
    bool usesPhotons() const { return m_photons != nullptr; }
    const PhotonMaps* photonMaps() const { return m_photons.get(); }  // null without photons
    // The shader variant: only what this scene and these settings need.
    const gl::Defines& variant() const { return m_variant; }
    const RenderPlan& plan() const { return m_plan; }
    // How the image is split into storage blocks.
    const ImageBands& imageBands() const { return m_bands; }

private:
    void uploadFrame(uint32_t passIndex, bool odd);
    // The half of the error estimate the next pass's samples go to (true: the odd sum).
    bool oddHalf() const;
    // The frame block for a pass of `settings`' image (`odd`: its half of the error estimate).
    gpu::GpuFrame frameOf(const RenderSettings& settings, uint32_t passIndex, bool odd) const;
    // Traces and builds the maps of photon pass p, seeded by its first eye pass.
    void buildPhotonPass(uint32_t photonPass);
    // The schedule's measure from photon pass 0 and its eye sample (`eyeSide`: the eye
    // counts; the photon counts are the maps' last pass).
    void measureFirstPass(PassWork eyeSide);

    RenderSettings m_settings;
    Camera m_camera;
    Bvh m_bvh;
    PackedScene m_packed;
    std::unique_ptr<GpuScene> m_gpuScene;
    RenderPlan m_plan;
    gl::Defines m_variant;
    std::unique_ptr<PhotonMaps> m_photons;
    std::unique_ptr<EyePasses> m_eye;
    std::unique_ptr<FirstHitPasses> m_firstHit;  // the render passes asked for; null: none
    // The output stages, from the image sums: the mean (EXR, tiles), the display image
    // (PNG), the error estimate.
    std::unique_ptr<ImageResolve> m_resolve;
    std::unique_ptr<ToneMap> m_toneMap;
    std::unique_ptr<ErrorEstimate> m_errorEstimate;
    gl::Buffer m_frame, m_evenSum, m_oddSum, m_resolved, m_display;
    ImageBands m_bands;  // how passes over the image split it (image_bands.h)
    DeviceMemoryPlan m_memory;
    gl::GpuProfiler m_profiler;
    RenderStats m_stats;
    int m_passes = 0;
    // Photon work reused: each photon pass's maps serve m_schedule.samplesOf(p) eye
    // passes. m_photonPass is the pass whose maps are built (-1: none yet, or a
    // restore left the maps to be rebuilt); m_samplesOnMap the eye passes they served.
    EyeSampleSchedule m_schedule;
    int m_photonPass = -1;
    uint32_t m_samplesOnMap = 0;
    uint32_t m_nextPhotonPass = 0;
    bool m_rebuildMap = false;
    // Eye samples in each half of the image sum (the error estimate's weights).
    uint64_t m_evenSamples = 0, m_oddSamples = 0;
    // setCamera(): the next pass estimates from the maps it has, even a spent one.
    bool m_reuseMap = false;
    bool m_needsCamera = false;  // a pass was left unfinished: setCamera() next
};

}  // namespace pf
