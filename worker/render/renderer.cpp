#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "bvh/bvh_builder.h"
#include "bvh/bvh_traverse_reference.h"
#include "common/error.h"
#include "common/log.h"
#include "gl/gpu_types.h"
#include "render/frame_constants.h"
#include "render/device_memory.h"
#include "render/image_bands.h"
#include "render/scene_layout.h"
#include "render/render_plan.h"
#include "render/settings_pose.h"
#include "scene/camera_selection.h"

namespace pf {
namespace {

// Paths per wave: enough to fill a large GPU, small enough that the wavefront
// buffers stay far below every implementation's storage-block limit.
constexpr uint32_t kMaxWave = 1u << 20;

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Renderer::Renderer(const Scene& scene, const RenderSettings& settings) : m_settings(settings) {
    m_settings.validate();
    const uint32_t pixels = uint32_t(settings.width) * uint32_t(settings.height);
    // The scene's triangles were placed at load time: they must be in the settings' pose.
    if (!samePose(scene.pose, scenePoseOf(settings))) {
        auto describe = [](const ScenePose& p) {
            return p.time ? "time " + std::to_string(*p.time) + " s of animation " + std::to_string(p.animation)
                          : std::string("at rest");
        };
        throw SettingsError("Renderer: the settings ask for the scene " + describe(scenePoseOf(settings)) +
                            ", but it was loaded " + describe(scene.pose) +
                            " (load it with LoadOptions::pose = scenePoseOf(settings))");
    }
    m_camera = selectCamera(scene, settings.camera, float(settings.width) / float(settings.height),
                            settings.cameraTransform);
    if (settings.yfov) m_camera.yfov = float(*settings.yfov);

    auto t0 = std::chrono::steady_clock::now();
    m_bvh = buildBvh(scene.positions);
    m_stats.bvhBuildSeconds = secondsSince(t0);
    m_packed = packScene(scene, m_bvh);
    log::debug("Renderer: BVH of " + std::to_string(m_bvh.nodes.size()) + " nodes, depth " +
               std::to_string(m_bvh.depth) + " in " + std::to_string(m_stats.bvhBuildSeconds) + " s");

    // No one storage block limits the scene or the image: the scene's arrays are
    // buffer textures (scene_layout.h), the image's buffers processed in bands and the
    // eye wave sized to fit a block (image_bands.h).
    const size_t block = storageBlockBytes(), align = storageOffsetAlignment();
    checkSceneFitsTexels(m_packed, bufferTextureTexels());
    m_plan = planRender(m_packed.features, settings);
    m_variant = m_plan.variant;
    const uint32_t gather = m_plan.finalGather;
    const size_t slotLayers = 1 + gather;
    const bool sppm = m_plan.photons && (m_plan.causticEstimator == Estimator::kSppm ||
                                         m_plan.globalEstimator == Estimator::kSppm);
    const size_t pixelBytes =
        std::max<size_t>({3 * sizeof(float), sppm ? 2 * slotLayers * sizeof(gpu::GpuSppmPixel) : 0,
                          settings.renderPasses.empty() ? 0 : sizeof(gpu::GpuFirstHitPixel)});
    const size_t pathBytes = slotLayers * std::max({sizeof(gpu::GpuRay), sizeof(gpu::GpuShadowRay),
                                                    sizeof(gpu::GpuEstimateQuery), sizeof(gpu::GpuHit)});
    const ImageSplit split = splitImage(pixels, std::min(pixels, kMaxWave / uint32_t(slotLayers)), pathBytes,
                                        pixelBytes, block, align);
    m_bands = split.bands;
    if (m_bands.count() > 1)
        log::info("Renderer: storage blocks of " + std::to_string(block >> 10) + " KiB: the image in " +
                  std::to_string(m_bands.count()) + " bands of " + std::to_string(m_bands.size(0)) +
                  " pixels, eye wave " + std::to_string(split.wave));
    // Refused before anything is uploaded when the device cannot hold it all.
    std::string budgetSource;
    const size_t budget = deviceMemoryBudget(&budgetSource);
    m_memory = planDeviceMemory(sceneCountsOf(m_packed, m_plan), settings);
    checkDeviceMemory(m_memory, budget, budgetSource);
    t0 = std::chrono::steady_clock::now();
    m_gpuScene = std::make_unique<GpuScene>(m_packed);
    if (m_plan.photons)
        m_photons = std::make_unique<PhotonMaps>(m_packed, settings, m_plan, m_variant, 1 + gather, m_bands);
    // SPPM updates its per-pixel statistics once per map: one eye sample per map.
    if (!m_photons || m_photons->sppm()) {
        if (settings.eyeSamplesPerMap > 1)
            log::warn("Renderer: eyeSamplesPerMap " + std::to_string(settings.eyeSamplesPerMap) +
                      " ignored: an SPPM map serves one eye sample (it counts each map once per pixel)");
        m_schedule = EyeSampleSchedule(1);
    } else {
        m_schedule = EyeSampleSchedule(settings.eyeSamplesPerMap == RenderSettings::kAutoPhotons
                                           ? 0u : uint32_t(settings.eyeSamplesPerMap));
    }
    m_eye = std::make_unique<EyePasses>(split.wave, gather, m_variant, m_bands);
    if (!settings.renderPasses.empty()) {
        // Each triangle slot's glTF node, in the BVH's order (objectIndex reads it); a
        // scene made in code has none (kNoNode).
        std::vector<uint32_t> nodes;
        const bool known = scene.nodeIndex.size() == scene.triangleCount();
        if (settings.wants(RenderPass::kObjectIndex))
            for (size_t t : m_bvh.triangleOrder) nodes.push_back(known ? scene.nodeIndex[t] : FirstHitPasses::kNoNode);
        m_firstHit = std::make_unique<FirstHitPasses>(settings.renderPasses, nodes, m_variant, m_bands);
    }
    m_resolve = std::make_unique<ImageResolve>(m_variant);
    m_toneMap = std::make_unique<ToneMap>(m_variant);
    m_errorEstimate = std::make_unique<ErrorEstimate>(m_variant);
    m_frame = gl::Buffer(sizeof(gpu::GpuFrame));
    m_evenSum = gl::Buffer(size_t(pixels) * 3 * sizeof(float));
    m_oddSum = gl::Buffer(size_t(pixels) * 3 * sizeof(float));
    m_resolved = gl::Buffer(size_t(pixels) * 3 * sizeof(float));
    m_display = gl::Buffer(size_t(pixels) * sizeof(uint32_t));
    gl::finish();
    m_stats.uploadSeconds = secondsSince(t0);
    m_stats.gpuBytes = m_gpuScene->bytes() + m_eye->bytes() + m_evenSum.size() * 3 + m_display.size() +
                       (m_firstHit ? m_firstHit->bytes() : 0);
    m_stats.deviceBytesPerTriangle = deviceBytesPerTriangle(m_packed);
    m_stats.plannedDeviceBytes = m_memory.total();
}

Renderer::~Renderer() {
    if (gl::profiler() == &m_profiler) gl::setProfiler(nullptr);
}

// The frame's pass seeds the random streams: a photon pass's first eye pass for its
// photons, the eye pass for the eye paths. The pixels' stratified sets run one per half
// of the error estimate (`odd`), indexed by the samples that half holds so far, so the
// two halves are independent replicates and their difference still measures the error
// (lib/pixel_sequence.glsl).
void Renderer::uploadFrame(uint32_t passIndex, bool odd) { m_frame.uploadValue(frameOf(m_settings, passIndex, odd)); }

bool Renderer::oddHalf() const {
    // With photons the halves of the error estimate share no map: a map's samples go to
    // its photon pass's half.
    return m_photons ? m_photonPass % 2 == 1 : m_passes % 2 == 1;
}

gpu::GpuFrame Renderer::frameOf(const RenderSettings& settings, uint32_t passIndex, bool odd) const {
    gpu::GpuFrame frame = makeFrame(m_camera, settings, m_packed, passIndex);
    frame.sequence = glm::uvec4(uint32_t(odd ? m_oddSamples : m_evenSamples), odd ? 1u : 0u, 0u, 0u);
    return frame;
}

void Renderer::buildPhotonPass(uint32_t photonPass) {
    // Photons are seeded by the photon pass's first eye pass: with one sample a map,
    // by the pass itself, as before the schedule; a rebuilt map draws what it drew.
    uploadFrame(uint32_t(m_schedule.firstEyePass(photonPass)), false);
    m_frame.bindUniform(BINDING_FRAME);
    m_photons->build(photonPass);
    const PhotonPassStats& p = m_photons->lastPass();
    m_stats.photonsEmitted += p.trace.emitted;
    m_stats.photonsStored += p.trace.caustic + p.trace.global;
    m_stats.photonsDropped += p.trace.causticDropped + p.trace.globalDropped + p.stencilDropped;
    m_stats.lastPhotonPass = p;
    m_photonPass = int(photonPass);
    m_rebuildMap = false;
    m_gpuScene->bind();
}

void Renderer::measureFirstPass(PassWork work) {
    const PhotonPassStats& p = m_photons->lastPass();
    work.photonsEmitted = p.trace.emitted;
    work.photonRays = p.trace.rays;
    work.photonsStored = uint64_t(p.trace.caustic) + p.trace.global;
    work.k = uint32_t(m_settings.k);
    m_schedule.setPhotonWorkPerPhoton(photonWorkPerPhoton(work));
}

void Renderer::setCamera(const Camera& camera) {
    m_camera = camera;
    m_evenSum.clear();
    m_oddSum.clear();
    m_passes = 0;
    m_evenSamples = m_oddSamples = 0;
    m_needsCamera = false;
    if (m_firstHit) m_firstHit->clear();
    if (m_photons && m_photons->sppm()) m_photons->resetSppm();
    if (m_photons) m_photons->viewChanged();
    m_reuseMap = m_photons && m_photonPass >= 0 && !m_rebuildMap;
}

std::optional<glm::vec3> Renderer::pick(double x, double y) const {
    if (!(x >= 0 && y >= 0 && x < m_settings.width && y < m_settings.height)) return std::nullopt;
    // camera_rays.comp's ray through the pixel's centre instead of a jittered point.
    const float tanHalf = std::tan(0.5f * m_camera.yfov), aspect = float(m_settings.width) / float(m_settings.height);
    const float ndcX = float(2.0 * x / m_settings.width - 1.0), ndcY = float(1.0 - 2.0 * y / m_settings.height);
    const glm::vec3 dirCamera = glm::normalize(glm::vec3(ndcX * tanHalf * aspect, ndcY * tanHalf, -1.0f));
    const glm::vec3 origin(m_camera.worldFromCamera[3]);
    const glm::vec3 direction = glm::normalize(glm::vec3(m_camera.worldFromCamera * glm::vec4(dirCamera, 0.0f)));
    const gpu::GpuHit hit = traverseClosest(m_bvh, m_packed.triangles, origin, direction, 0.0f, 1e30f);
    if (hit.triangle == NO_HIT) return std::nullopt;
    return origin + hit.t * direction;
}

Image Renderer::preview(int factor) {
    if (factor < 1) throw SettingsError("Renderer::preview(): factor must be at least 1");
    if (m_photons && (m_photonPass < 0 || m_rebuildMap))
        throw SettingsError("Renderer::preview(): no photon maps yet (render a pass first)");
    RenderSettings coarse = m_settings;
    coarse.width = std::max(1, m_settings.width / factor);
    coarse.height = std::max(1, m_settings.height / factor);
    const uint32_t pixels = uint32_t(coarse.width) * uint32_t(coarse.height);
    gl::setProfiler(&m_profiler);
    // The small image's frame: the same camera, pixel i of the coarse grid, the numbers
    // the next pass draws (its half: the maps' photon pass, as renderPass takes it). The
    // even sum is free (setCamera cleared it; cleared again below) and holds the samples.
    m_frame.uploadValue(frameOf(coarse, uint32_t(m_passes), oddHalf()));
    m_frame.bindUniform(BINDING_FRAME);
    m_gpuScene->bind();
    std::vector<MapEstimate> estimates = m_photons ? m_photons->estimates() : std::vector<MapEstimate>{};
    // The coarse pixels have no connections: the maps carry every caustic.
    for (MapEstimate& e : estimates) e.cameraConnections = 0;
    m_eye->setCameraSplat(nullptr);
    m_eye->setFirstHitPasses(nullptr);  // the coarse samples are not the image's
    if (m_photons) m_photons->bindViewOccupancy();
    m_evenSum.clear();
    for (uint32_t first = 0; first < pixels; first += m_eye->waveSize())
        m_eye->traceWave(first, std::min(m_eye->waveSize(), pixels - first), m_plan.eyeDepth, m_evenSum, estimates);
    const std::vector<float> small = m_evenSum.download<float>(size_t(pixels) * 3);
    m_evenSum.clear();
    if (m_photons && m_photons->sppm()) m_photons->resetSppm();  // the coarse queries seeded radii
    m_eye->stats().clear();
    gl::setProfiler(nullptr);
    Image out;
    out.width = m_settings.width;
    out.height = m_settings.height;
    out.rgb.resize(size_t(out.width) * out.height * 3);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const size_t from = 3 * (size_t(std::min(y / factor, coarse.height - 1)) * coarse.width +
                                     size_t(std::min(x / factor, coarse.width - 1)));
            std::copy_n(small.begin() + long(from), 3, out.rgb.begin() + long(3 * (size_t(y) * out.width + x)));
        }
    return out;
}

void Renderer::renderPass() { renderPassUnless({}, 1); }

bool Renderer::renderPassUnless(const std::function<bool()>& interrupted, uint32_t checks) {
    if (m_needsCamera)
        throw SettingsError("Renderer::renderPass(): the last pass was interrupted; setCamera() first");
    gl::setProfiler(&m_profiler);
    m_gpuScene->bind();
    const uint32_t pixels = uint32_t(m_settings.width) * uint32_t(m_settings.height);
    std::vector<MapEstimate> estimates;
    if (m_photons) {
        // Fresh photons with their own seed for every photon pass (progressive,
        // consistent); each pass's maps serve the schedule's eye samples, and the first
        // pass after setCamera() the maps on the GPU, spent or not.
        const bool spent = m_photonPass < 0 || m_samplesOnMap >= m_schedule.samplesOf(uint32_t(m_photonPass));
        if (spent && !m_reuseMap) {
            const uint32_t p = m_nextPhotonPass++;
            if (p == m_schedule.photonPasses()) m_schedule.addPhotonPass(m_photons->plannedEmitted(p));
            buildPhotonPass(p);
            m_samplesOnMap = 0;
        } else if (m_rebuildMap) {
            buildPhotonPass(uint32_t(m_photonPass));  // restored mid-map: the same map again
        }
        m_reuseMap = false;
        estimates = m_photons->estimates();
        m_photons->bindViewOccupancy();
    }
    const bool odd = oddHalf();
    uploadFrame(uint32_t(m_passes), odd);
    m_frame.bindUniform(BINDING_FRAME);
    if (m_photons) m_photons->connectToCamera();  // this pass's camera, the radii before its estimates
    m_eye->setCameraSplat(m_photons ? m_photons->cameraSplat() : nullptr);
    m_eye->setFirstHitPasses(m_firstHit.get());
    const gl::Buffer& sum = odd ? m_oddSum : m_evenSum;
    // Parts of a wave stay inside it (and so inside its band of the image).
    const uint32_t wave = m_eye->waveSize();
    const uint32_t part =
        interrupted && checks > 1 ? std::max(1u, (std::min(wave, pixels) + checks - 1) / checks) : wave;
    for (uint32_t first = 0; first < pixels;) {
        const uint32_t waveEnd = std::min(pixels, (first / wave + 1) * wave);
        const uint32_t count = std::min(part, waveEnd - first);
        m_eye->traceWave(first, count, m_plan.eyeDepth, sum, estimates);
        first += count;
        if (first < pixels && interrupted && interrupted()) {
            m_profiler.collect();
            gl::setProfiler(nullptr);
            m_eye->stats().clear();
            m_needsCamera = true;
            return false;
        }
    }
    ++m_passes;
    ++m_samplesOnMap;
    ++(odd ? m_oddSamples : m_evenSamples);
    m_profiler.collect();  // one wait per pass: the progress report needs it anyway
    gl::setProfiler(nullptr);
    // Counters are 32-bit on the GPU; fold them into 64-bit totals every pass.
    const auto counters = m_eye->stats().downloadOne<gpu::GpuStats>();
    m_stats.eyeRays += counters.raysTraced;
    m_stats.shadowRays += counters.shadowRaysTraced;
    m_stats.nonFiniteSamples += counters.nonFiniteSamples;
    m_stats.truncatedSearches += counters.truncatedSearches;
    m_stats.causticEstimatesLit += counters.causticEstimatesLit;
    if (m_photons) {
        m_photons->setCausticSeen(counters.causticEstimatesLit > 0);
        if (m_photonPass == 0 && m_samplesOnMap == 1 && m_schedule.fixed() == 0 &&
            !(m_schedule.photonWorkPerPhoton() > 0)) {
            PassWork eye;
            eye.eyeRays = counters.raysTraced;
            eye.shadowRays = counters.shadowRaysTraced;
            eye.estimateQueries = uint64_t(counters.estimateQueries) * estimates.size();
            measureFirstPass(eye);
        }
    }
    m_eye->stats().clear();
    return true;
}

Image Renderer::image() {
    const uint32_t pixels = uint32_t(m_settings.width) * uint32_t(m_settings.height);
    gl::setProfiler(&m_profiler);
    m_resolve->run(m_evenSum, m_oddSum, m_resolved, m_bands, m_passes);
    gl::setProfiler(nullptr);
    Image out;
    out.width = m_settings.width;
    out.height = m_settings.height;
    out.rgb = m_resolved.download<float>(size_t(pixels) * 3);
    if (m_firstHit) out.layers = m_firstHit->read(out.width, out.height);
    return out;
}

const gl::Buffer& Renderer::resolvedMean() {
    gl::setProfiler(&m_profiler);
    m_resolve->run(m_evenSum, m_oddSum, m_resolved, m_bands, m_passes);
    gl::setProfiler(nullptr);
    return m_resolved;
}

DisplayImage Renderer::displayImage() {
    const uint32_t pixels = uint32_t(m_settings.width) * uint32_t(m_settings.height);
    gl::setProfiler(&m_profiler);
    m_resolve->run(m_evenSum, m_oddSum, m_resolved, m_bands, m_passes);
    m_toneMap->run(m_resolved, m_display, m_bands, m_settings.exposure, m_settings.toneCurve);
    gl::setProfiler(nullptr);
    DisplayImage out;
    out.width = m_settings.width;
    out.height = m_settings.height;
    out.rgba8 = m_display.download<uint32_t>(pixels);
    return out;
}

Checkpoint Renderer::checkpoint() {
    const size_t n = size_t(m_settings.width) * m_settings.height * 3;
    Checkpoint c;
    c.width = m_settings.width;
    c.height = m_settings.height;
    c.passes = m_passes;
    c.photonRadius = m_photons ? m_photons->startRadius() : 0.0f;
    c.photonWorkPerPhoton = float(m_schedule.photonWorkPerPhoton());
    c.evenSum = m_evenSum.download<float>(n);
    c.oddSum = m_oddSum.download<float>(n);
    if (m_photons && m_photons->sppm()) c.sppmPixels = m_photons->downloadSppm();
    return c;
}

void Renderer::restore(const Checkpoint& c) {
    const size_t n = size_t(m_settings.width) * m_settings.height * 3;
    if (c.width != m_settings.width || c.height != m_settings.height || c.evenSum.size() != n ||
        c.oddSum.size() != n || c.passes < 0)
        throw SettingsError("Renderer::restore(): checkpoint of " + std::to_string(c.width) + "x" +
                            std::to_string(c.height) + " does not fit a " + std::to_string(m_settings.width) +
                            "x" + std::to_string(m_settings.height) + " render");
    m_evenSum.upload(c.evenSum.data(), n * sizeof(float));
    m_oddSum.upload(c.oddSum.data(), n * sizeof(float));
    m_passes = c.passes;
    if (m_firstHit) m_firstHit->clear();  // not in a checkpoint: the passes restart here
    m_evenSamples = uint64_t(m_passes + 1) / 2;  // by pass parity without photons
    // The radius schedule continues from the interrupted render's first radius, not
    // from one measured on the photons of the pass it resumes at.
    if (m_photons && c.photonRadius > 0) m_photons->setStartRadius(c.photonRadius);
    if (m_photons && m_photons->sppm() && !c.sppmPixels.empty()) m_photons->uploadSppm(c.sppmPixels);
    // The schedule of the interrupted render, up to the photon pass that pass
    // `passes` belongs to; mid-map, that map is rebuilt (same seed) by the next pass.
    if (m_photons) {
        m_schedule = EyeSampleSchedule(m_schedule.fixed());
        m_schedule.setPhotonWorkPerPhoton(c.photonWorkPerPhoton > 0 ? c.photonWorkPerPhoton : 0.0);
        uint32_t p = 0;
        for (;; ++p) {
            if (p == m_schedule.photonPasses()) m_schedule.addPhotonPass(m_photons->plannedEmitted(p));
            if (uint64_t(m_passes) < m_schedule.firstEyePass(p) + m_schedule.samplesOf(p)) break;
        }
        const uint64_t into = uint64_t(m_passes) - m_schedule.firstEyePass(p);
        if (into == 0) {
            m_photonPass = -1;  // the next pass starts photon pass p
            m_nextPhotonPass = p;
        } else {
            m_photonPass = int(p);
            m_samplesOnMap = uint32_t(into);
            m_nextPhotonPass = p + 1;
            m_rebuildMap = true;  // the maps held are another pass's (or none): rebuild p
        }
        m_evenSamples = m_schedule.samplesInHalf(uint64_t(m_passes), false);  // by photon pass
    }
    m_oddSamples = uint64_t(m_passes) - m_evenSamples;
}

float Renderer::errorEstimate() {
    const uint64_t even = m_evenSamples, odd = m_oddSamples;
    if (even == 0 || odd == 0) return std::numeric_limits<float>::quiet_NaN();
    gl::setProfiler(&m_profiler);
    // The resolved and display buffers are free between outputs: scratch and result.
    const float e = m_errorEstimate->run(m_evenSum, m_oddSum, m_resolved, m_display, m_bands, uint32_t(even),
                                         uint32_t(odd));
    gl::setProfiler(nullptr);
    return e;
}

RenderStats Renderer::stats() {
    m_profiler.collect();
    RenderStats s = m_stats;
    s.passes = m_passes;
    s.photonPasses = m_nextPhotonPass;
    s.eyeSamplesPerMap = m_photonPass >= 0 ? m_schedule.samplesOf(uint32_t(m_photonPass)) : 0;
    s.photonWorkPerPhoton = m_schedule.photonWorkPerPhoton();
    s.stages = m_profiler.stages();
    s.stageClock = m_profiler.clock();
    return s;
}

}  // namespace pf
