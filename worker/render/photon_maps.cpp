#include "render/photon_maps.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "common/log.h"
#include "gl/dispatch.h"
#include "render/sppm_cell_size.h"

namespace pf {
namespace {

constexpr uint32_t kPhotonWave = 1u << 18;
// Without a guide to teach, usefulness is only a statistic: the eye marks the view and
// the stored photons are counted every this many photon passes (on the Cornell box at
// 256x256 counting every pass cost 2% of the GPU time).
constexpr uint32_t kUnguidedUsefulnessEvery = 8;

// The photons the caustic map's come from: the aimed ones, or the regular ones where
// none are aimed (the budget aims some only with a caustic map and mirrors or glass).
uint32_t causticSource(const PassPhotons& c) {
    return std::max(c.causticPhotons > 0 ? c.causticPhotons : c.photons, 1u);
}

}  // namespace

PhotonMaps::PhotonMaps(const PackedScene& scene, const RenderSettings& settings, const RenderPlan& plan,
                       const gl::Defines& variant, uint32_t slotLayers, const ImageBands& bands)
    : m_settings(settings),
      m_budget(settings, plan.causticMap && !scene.specularBounds.empty()),
      m_bounds(scene.bounds),
      m_specularBounds(scene.specularBounds),
      m_surfaceArea(scene.surfaceArea),
      m_useCaustic(plan.causticMap),
      m_sppmMap{plan.causticEstimator == Estimator::kSppm, plan.globalEstimator == Estimator::kSppm} {
    const uint32_t pixels = uint32_t(settings.width) * uint32_t(settings.height);
    m_bands = bands.pixels() == pixels ? bands : ImageBands(pixels, pixels);
    m_slotLayers = slotLayers;
    // Zeroed statistics: every pixel starts unseeded (R = 0).
    m_sppmEntries = sppm() ? uint32_t(settings.width) * uint32_t(settings.height) * slotLayers : 0u;
    m_sppmPixels = gl::Buffer(std::max<size_t>(1, size_t(m_sppmEntries) * 2) * sizeof(gpu::GpuSppmPixel));
    m_sppmPixels.clear();
    m_sppmRadii = gl::Buffer(2 * SPPM_RADIUS_BINS * sizeof(uint32_t));
    m_sppmRadii.clear();
    m_cameraConnections = plan.cameraConnections;
    if (m_cameraConnections != kCameraConnectionsOff) {
        m_cameraSplat = gl::Buffer(size_t(pixels) * CAMERA_SPLAT_WORDS * sizeof(uint32_t));
        m_cameraConnect = gl::ComputeProgram("photons/camera_connect.comp", variant);
    }
    m_firstCounts = m_budget.forPass(0);
    const uint32_t photons = m_firstCounts.photons;
    // A diffuse photon path stores about 1 / (1 - albedo) photons; 4 covers albedo 0.75.
    // Later passes with more photons ("auto") reserve ahead from what the last one stored.
    const uint32_t globalCapacity = std::max(1024u, photons * 4u);
    // A targeted caustic photon stores at most once (its path ends at the first diffuse
    // hit); untargeted, caustic photons are a fraction of the regular ones.
    const uint32_t causticCapacity =
        m_useCaustic ? std::max(1024u, std::max(photons, m_firstCounts.causticPhotons)) : 0u;
    const uint32_t wave = std::max(m_budget.most(uint32_t(settings.passes)).photons, 1u);
    m_tracer = std::make_unique<PhotonTracer>(std::min(kPhotonWave, wave), causticCapacity, globalCapacity, variant);
    m_builder = makePhotonMapBuilder(settings.photonMap);
    m_guide = std::make_unique<EmissionGuide>(
        plan.emissionGuide
            ? guidedLightCount(settings.emissionGuide, scene.lights.guidedLights, scene.lights.directionalLights)
            : 0u,
        variant);
}

PassPhotons PhotonMaps::countsForPass(uint32_t pass) const {
    PassPhotons c = m_budget.forPass(pass, m_causticSeen);
    if (!m_budget.automatic() || !(m_globalYield > 0 || m_causticYield > 0)) return c;
    // "auto" never asks for more than the buffers may hold: a dropped photon darkens
    // the image, a smaller count only blurs it a little more. Both counts shrink by one
    // factor, so that their ratio (and the caustic radius) stays.
    const double capacity = 0.8 * m_tracer->maxCapacity();
    double scale = 1.0;
    if (m_globalYield > 0) scale = std::min(scale, capacity / (m_globalYield * std::max(c.photons, 1u)));
    if (m_causticYield > 0) scale = std::min(scale, capacity / (m_causticYield * causticSource(c)));
    c.photons = uint32_t(c.photons * scale);
    c.causticPhotons = uint32_t(c.causticPhotons * scale);
    return c;
}

float PhotonMaps::radiusForPass(float r1, uint32_t pass, double photons) const {
    // SPPM's scene-wide schedule only sizes the grid; its radii are per pixel.
    if (m_settings.estimator == Estimator::kKnn || m_settings.estimator == Estimator::kRadius) return r1;
    double r2 = double(r1) * r1 / std::max(photons, 1e-9);
    for (uint32_t i = 1; i <= pass; ++i) r2 *= (i + m_settings.alpha) / (i + 1.0);
    return float(std::sqrt(r2));
}

void PhotonMaps::build(uint32_t pass) {
    m_pass = pass;
    // What the eye passes of the last pass read teaches the guides where to send these
    // (before reserve(), which may replace the buffers that hold the last pass).
    const bool learning = m_traced && m_viewMarked;
    if (learning) {
        m_usefulness.globalStored = m_last.trace.global;
        m_usefulness.causticStored = m_useCaustic ? m_last.trace.caustic : 0u;
        m_guide->learn(m_tracer->globalPhotons(), m_usefulness.globalStored, m_tracer->causticPhotons(),
                       m_usefulness.causticStored);
        m_usefulnessOf = m_last.counts;
    }
    m_viewMarked = m_guide->guides() > 0 || pass % kUnguidedUsefulnessEvery == 0;
    const PassPhotons counts = countsForPass(pass);
    if (m_globalYield > 0 || m_causticYield > 0) {
        // Room for this pass's photons at the last pass's yield, so that a growing count
        // does not trace the pass twice (PhotonTracer::trace grows and retraces).
        auto room = [](double yield, uint32_t photons) { return uint32_t(std::min(4e9, 1.25 * yield * photons)); };
        m_tracer->reserve(m_useCaustic ? room(m_causticYield, causticSource(counts)) : 0u,
                          room(m_globalYield, counts.photons));
    }
    m_guide->bindForEmission();
    PhotonTraceOptions options;
    options.guidedLights = m_guide->guidedLights();
    options.photons = counts.photons;
    options.maxBounces = uint32_t(m_settings.photonBounces);
    options.storeDirect = m_settings.finalGather > 0;
    options.storeCaustic = m_useCaustic;
    options.causticPhotons = counts.causticPhotons;  // 0 without a caustic map or mirrors and glass
    options.lightVertices = m_cameraConnections != kCameraConnectionsOff;
    if (counts.causticPhotons > 0) {
        const glm::vec3 c = m_specularBounds.center();
        options.target = glm::vec4(c, std::max(1e-30f, 0.5f * glm::length(m_specularBounds.extent())));
    }
    m_last = {};
    m_last.counts = counts;
    m_last.trace = m_tracer->trace(options);
    m_traced = true;
    if (learning) {  // the GPU caught up in trace(): no extra wait
        const PhotonUsefulness counted = m_guide->usefulness();
        m_usefulness.globalUseful = counted.globalUseful;
        m_usefulness.causticUseful = counted.causticUseful;
        m_usefulness.guideUseful = counted.guideUseful;
        m_usefulness.measured = true;
    }
    m_last.usefulness = m_usefulness;
    m_last.usefulnessOf = m_usefulnessOf;

    const PhotonTraceResult& t = m_last.trace;
    m_globalYield = double(t.global + t.globalDropped) / std::max(counts.photons, 1u);
    m_causticYield = double(t.caustic + t.causticDropped) / causticSource(counts);
    // This pass's photons over the first pass's, per map: the radii follow the density.
    const double globalGrowth = double(std::max(counts.photons, 1u)) / std::max(m_firstCounts.photons, 1u);
    const double causticGrowth = double(causticSource(counts)) / causticSource(m_firstCounts);
    if (m_r1 == 0) {
        if (m_settings.radius > 0) {
            m_r1 = float(m_settings.radius);
        } else {
            // The radius for the first pass's count, wherever the render starts.
            const double stored = std::max<double>(t.global + t.caustic, 1) / globalGrowth;
            m_r1 = float(std::sqrt(m_settings.k * m_surfaceArea / (3.14159265358979 * stored)));
            if (!(m_r1 > 0)) m_r1 = 1e-3f * std::max(1e-30f, glm::length(m_bounds.extent()));
        }
        log::debug("PhotonMaps: starting radius " + std::to_string(m_r1));
    }
    if (sppm() && pass > 0) readSppmRadii();
    PhotonGridOptions gridOptions;
    gridOptions.cellSize = float(m_settings.gridCell);
    const float pad = 1e-5f * std::max(1e-30f, glm::length(m_bounds.extent()));
    auto buildOne = [&](const gl::Buffer& photons, uint32_t count, PhotonMap& map, float radius,
                        float sppmCell, const Bounds& stored, bool sppmMap) {
        // Cells about one gather radius wide keep a query within a few cells; with
        // SPPM, the size of least work for the radii of the last pass (sppm_cell_size.h).
        PhotonGridOptions o = gridOptions;
        if (!(o.cellSize > 0)) o.cellSize = std::max(sppmCell > 0 ? sppmCell : radius, 1e-30f);
        // Photons lie on surfaces: a volume grid of radius-sized cells would be mostly
        // empty, so the cell count follows the photon count instead.
        o.maxCells = std::clamp<uint32_t>((sppmMap ? 4 : 2) * count, 4096u, 1u << 24);
        // The grid spans the stored photons only (every photon lies inside it).
        Bounds box = stored;
        if (box.empty()) box = m_bounds;
        box.min -= glm::vec3(pad);
        box.max += glm::vec3(pad);
        gpu::GpuPhotonGrid grid = choosePhotonGrid(box, m_surfaceArea, count, o);
        m_builder->build(photons, count, grid, map);
        return std::pair<uint32_t, float>(grid.dims.w, grid.origin.w);
    };
    // The radii keep their schedule under guides: the photons a guide moves into the
    // view add to the photons of each estimate (less noise), at the schedule's bias.
    const float globalRadius = radiusForPass(m_r1, pass, globalGrowth);
    const float causticRadius = radiusForPass(0.5f * m_r1, pass, causticGrowth);
    m_last.globalPppmRadius = globalRadius;
    m_last.causticPppmRadius = causticRadius;
    m_last.globalRadius = m_sppmMap[1] ? m_sppmMedian[1] : globalRadius;
    m_last.causticRadius = m_sppmMap[0] ? m_sppmMedian[0] : causticRadius;
    std::tie(m_last.globalCells, m_last.globalCellSize) =
        buildOne(m_tracer->globalPhotons(), t.global, m_global, globalRadius, m_sppmCell[1], t.globalBounds,
                 m_sppmMap[1]);
    m_last.stencilDropped = m_global.info.counts.z;
    if (m_useCaustic) {
        std::tie(m_last.causticCells, m_last.causticCellSize) =
            buildOne(m_tracer->causticPhotons(), t.caustic, m_caustic, causticRadius, m_sppmCell[0],
                     t.causticBounds, m_sppmMap[0]);
        m_last.stencilDropped += m_caustic.info.counts.z;
    }
}

void PhotonMaps::connectToCamera() {
    if (m_cameraConnections == kCameraConnectionsOff) return;
    m_cameraSplat.clear();
    const uint32_t vertices = std::min(m_last.trace.caustic, m_tracer->causticCapacity());
    if (vertices == 0) return;
    m_tracer->lightVertices().bindStorage(BINDING_LIGHT_VERTICES);
    m_cameraConnect.set("u_count", vertices);
    m_cameraConnect.set("u_weighting", m_cameraConnections == kCameraConnectionsWeighted ? 1u : 0u);
    m_cameraConnect.set("u_radiusCap", m_last.causticPppmRadius);
    // A band at a time, as the estimates bind the statistics (eye_passes.cpp): each
    // band's caustic entries of layer 0 come first in its range.
    const size_t entryBytes = 2 * size_t(m_slotLayers) * sizeof(gpu::GpuSppmPixel);
    const size_t splatBytes = CAMERA_SPLAT_WORDS * sizeof(uint32_t);
    for (uint32_t b = 0; b < m_bands.count(); ++b) {
        const uint32_t first = m_bands.first(b), n = m_bands.size(b);
        if (n == 0) continue;
        m_sppmPixels.bindStorageRange(BINDING_SPPM_PIXELS, first * entryBytes, n * entryBytes);
        m_cameraSplat.bindStorageRange(BINDING_CAMERA_SPLAT, first * splatBytes, n * splatBytes);
        m_cameraConnect.set("u_firstPixel", first);
        m_cameraConnect.set("u_bandPixels", n);
        gl::dispatch("photons: connect to camera", m_cameraConnect, vertices);
    }
}

// Where entry (map, layer, pixel) of the plain order lies in the band-by-band layout.
size_t PhotonMaps::bandedEntry(size_t plain) const {
    const size_t pixels = m_bands.pixels();
    const size_t pixel = plain % pixels, layer = (plain / pixels) % m_slotLayers, map = plain / (pixels * m_slotLayers);
    const uint32_t b = m_bands.bandOf(uint32_t(pixel));
    const size_t first = m_bands.first(b), n = m_bands.size(b);
    return first * 2 * m_slotLayers + (map * m_slotLayers + layer) * n + (pixel - first);
}

std::vector<float> PhotonMaps::downloadSppm() const {
    constexpr size_t k = sizeof(gpu::GpuSppmPixel) / sizeof(float);
    const size_t entries = size_t(m_sppmEntries) * 2;
    std::vector<float> banded = m_sppmPixels.download<float>(entries * k);
    if (m_bands.count() <= 1) return banded;
    std::vector<float> plain(banded.size());
    for (size_t e = 0; e < entries; ++e)
        std::copy_n(&banded[bandedEntry(e) * k], k, &plain[e * k]);
    return plain;
}

void PhotonMaps::uploadSppm(const std::vector<float>& floats) {
    const size_t n = size_t(m_sppmEntries) * 2 * sizeof(gpu::GpuSppmPixel) / sizeof(float);
    if (floats.size() != n) {
        log::warn("PhotonMaps::uploadSppm(): " + std::to_string(floats.size()) + " floats for " + std::to_string(n) +
                  "; every pixel reseeds its radius");
        return;
    }
    if (m_bands.count() <= 1) {
        m_sppmPixels.upload(floats.data(), n * sizeof(float));
        return;
    }
    constexpr size_t k = sizeof(gpu::GpuSppmPixel) / sizeof(float);
    std::vector<float> banded(n);
    for (size_t e = 0; e < n / k; ++e) std::copy_n(&floats[e * k], k, &banded[bandedEntry(e) * k]);
    m_sppmPixels.upload(banded.data(), n * sizeof(float));
}

void PhotonMaps::readSppmRadii() {
    // The one read-back SPPM adds to a pass: the previous estimates' radius histogram.
    const auto bins = m_sppmRadii.download<uint32_t>(2 * SPPM_RADIUS_BINS);
    m_sppmRadii.clear();
    const float limit = 4.0f * m_r1;  // the seeding search's limit, the histogram's scale
    for (int map = 0; map < 2; ++map) {
        const SppmRadiusBins h{std::span<const uint32_t>(bins.data() + map * SPPM_RADIUS_BINS, SPPM_RADIUS_BINS),
                               limit};
        const float median = sppmMedianRadius(h);
        if (!(median > 0)) continue;  // no queries: keep the last sizes (or none)
        m_sppmMedian[map] = median;
        m_sppmCell[map] = sppmCellSize(h, uint32_t(m_settings.k), KNN_DEFAULT_MAX_CELLS, KNN_DEFAULT_MAX_EXAMINED);
    }
}

std::vector<MapEstimate> PhotonMaps::estimates() const {
    std::vector<MapEstimate> out;
    const bool knn = m_settings.estimator == Estimator::kKnn;
    auto add = [&](const PhotonMap& map, uint32_t bit, float radius) {
        const bool sppmMap = m_sppmMap[bit == ESTIMATE_CAUSTIC ? 0 : 1];
        MapEstimate e;
        e.map = &map;
        e.bit = bit;
        e.estimator = sppmMap ? kEstimatorSppm : knn ? kEstimatorKnn : kEstimatorRadius;
        e.k = uint32_t(m_settings.k);
        e.radius = (knn || sppmMap) ? 4.0f * m_r1 : radius;
        e.coneFilter = m_settings.coneFilter;
        e.sppmPixels = &m_sppmPixels;
        e.sppmRadii = &m_sppmRadii;
        e.sppmMap = bit == ESTIMATE_CAUSTIC ? 0u : 1u;
        e.radiusBase = bit == ESTIMATE_CAUSTIC ? 0u : uint32_t(SPPM_RADIUS_BINS);
        e.alpha = float(m_settings.alpha);
        e.radiusCap = bit == ESTIMATE_CAUSTIC ? m_last.causticPppmRadius : m_last.globalPppmRadius;
        e.markView = m_viewMarked;
        e.cameraConnections = bit == ESTIMATE_CAUSTIC ? m_cameraConnections : 0u;
        out.push_back(e);
    };
    if (m_useCaustic && m_last.trace.caustic > 0) add(m_caustic, ESTIMATE_CAUSTIC, m_last.causticRadius);
    if (m_last.trace.global > 0) add(m_global, ESTIMATE_GLOBAL, m_last.globalRadius);
    return out;
}

}  // namespace pf
