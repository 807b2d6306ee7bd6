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

}  // namespace

PhotonMaps::PhotonMaps(const PackedScene& scene, const RenderSettings& settings, const RenderPlan& plan,
                       const gl::Defines& variant, uint32_t slotLayers)
    : m_settings(settings),
      m_bounds(scene.bounds),
      m_specularBounds(scene.specularBounds),
      m_surfaceArea(scene.surfaceArea),
      m_useCaustic(plan.causticMap),
      m_sppmMap{plan.causticEstimator == "sppm", plan.globalEstimator == "sppm"} {
    // Zeroed statistics: every pixel starts unseeded (R = 0).
    m_sppmEntries = sppm() ? uint32_t(settings.width) * uint32_t(settings.height) * slotLayers : 0u;
    m_sppmPixels = gl::Buffer(std::max<size_t>(1, size_t(m_sppmEntries) * 2) * sizeof(gpu::GpuSppmPixel));
    m_sppmPixels.clear();
    m_sppmRadii = gl::Buffer(2 * SPPM_RADIUS_BINS * sizeof(uint32_t));
    m_sppmRadii.clear();
    const uint32_t photons = uint32_t(settings.photons);
    // A diffuse photon path stores about 1 / (1 - albedo) photons; 4 covers albedo 0.75.
    const uint32_t globalCapacity = std::max(1024u, photons * 4u);
    // A targeted caustic photon stores at most once (its path ends at the first diffuse
    // hit); untargeted, caustic photons are a fraction of the regular ones.
    const uint32_t causticCapacity =
        m_useCaustic ? std::max(1024u, std::max(photons, uint32_t(settings.causticPhotons))) : 0u;
    m_tracer = std::make_unique<PhotonTracer>(std::min(kPhotonWave, std::max(photons, 1u)), causticCapacity,
                                              globalCapacity, variant);
    m_builder = makePhotonMapBuilder(settings.photonMap);
}

float PhotonMaps::radiusForPass(float r1, uint32_t pass) const {
    // SPPM's scene-wide schedule only sizes the grid; its radii are per pixel.
    if (m_settings.estimator == "knn" || m_settings.estimator == "radius") return r1;
    double r2 = double(r1) * r1;
    for (uint32_t i = 1; i <= pass; ++i) r2 *= (i + m_settings.alpha) / (i + 1.0);
    return float(std::sqrt(r2));
}

void PhotonMaps::build(uint32_t pass) {
    m_pass = pass;
    PhotonTraceOptions options;
    options.photons = uint32_t(m_settings.photons);
    options.maxBounces = uint32_t(m_settings.photonBounces);
    options.storeDirect = m_settings.finalGather > 0;
    options.storeCaustic = m_useCaustic;
    if (m_useCaustic && !m_specularBounds.empty()) {
        options.causticPhotons = uint32_t(m_settings.causticPhotons);
        const glm::vec3 c = m_specularBounds.center();
        options.target = glm::vec4(c, std::max(1e-30f, 0.5f * glm::length(m_specularBounds.extent())));
    }
    m_last = {};
    m_last.trace = m_tracer->trace(options);

    const PhotonTraceResult& t = m_last.trace;
    if (m_r1 == 0) {
        if (m_settings.radius > 0) {
            m_r1 = float(m_settings.radius);
        } else {
            const double stored = std::max<double>(t.global + t.caustic, 1);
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
    m_last.globalRadius = m_sppmMap[1] ? m_sppmMedian[1] : radiusForPass(m_r1, pass);
    m_last.causticRadius = m_sppmMap[0] ? m_sppmMedian[0] : radiusForPass(0.5f * m_r1, pass);
    std::tie(m_last.globalCells, m_last.globalCellSize) =
        buildOne(m_tracer->globalPhotons(), t.global, m_global, radiusForPass(m_r1, pass), m_sppmCell[1],
                 t.globalBounds, m_sppmMap[1]);
    m_last.stencilDropped = m_global.info.counts.z;
    if (m_useCaustic) {
        std::tie(m_last.causticCells, m_last.causticCellSize) =
            buildOne(m_tracer->causticPhotons(), t.caustic, m_caustic, radiusForPass(0.5f * m_r1, pass),
                     m_sppmCell[0], t.causticBounds, m_sppmMap[0]);
        m_last.stencilDropped += m_caustic.info.counts.z;
    }
}

std::vector<float> PhotonMaps::downloadSppm() const {
    return m_sppmPixels.download<float>(size_t(m_sppmEntries) * 2 * sizeof(gpu::GpuSppmPixel) / sizeof(float));
}

void PhotonMaps::uploadSppm(const std::vector<float>& floats) {
    const size_t n = size_t(m_sppmEntries) * 2 * sizeof(gpu::GpuSppmPixel) / sizeof(float);
    if (floats.size() != n) {
        log::warn("PhotonMaps::uploadSppm(): " + std::to_string(floats.size()) + " floats for " + std::to_string(n) +
                  "; every pixel reseeds its radius");
        return;
    }
    m_sppmPixels.upload(floats.data(), n * sizeof(float));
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
    const bool knn = m_settings.estimator == "knn";
    auto add = [&](const PhotonMap& map, uint32_t bit, float radius) {
        const bool sppmMap = m_sppmMap[bit == ESTIMATE_CAUSTIC ? 0 : 1];
        MapEstimate e;
        e.map = &map;
        e.bit = bit;
        e.estimator = sppmMap ? 2u : knn ? 0u : 1u;
        e.k = uint32_t(m_settings.k);
        e.radius = (knn || sppmMap) ? 4.0f * m_r1 : radius;
        e.coneFilter = m_settings.coneFilter;
        e.sppmPixels = &m_sppmPixels;
        e.sppmRadii = &m_sppmRadii;
        e.sppmBase = bit == ESTIMATE_CAUSTIC ? 0u : m_sppmEntries;
        e.radiusBase = bit == ESTIMATE_CAUSTIC ? 0u : uint32_t(SPPM_RADIUS_BINS);
        e.pixelCount = uint32_t(m_settings.width) * uint32_t(m_settings.height);
        e.alpha = float(m_settings.alpha);
        out.push_back(e);
    };
    if (m_useCaustic && m_last.trace.caustic > 0) add(m_caustic, ESTIMATE_CAUSTIC, m_last.causticRadius);
    if (m_last.trace.global > 0) add(m_global, ESTIMATE_GLOBAL, m_last.globalRadius);
    return out;
}

}  // namespace pf
