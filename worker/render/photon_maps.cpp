#include "render/photon_maps.h"

#include <algorithm>
#include <cmath>

#include "common/log.h"
#include "gl/dispatch.h"

namespace pf {
namespace {

constexpr uint32_t kPhotonWave = 1u << 18;

}  // namespace

PhotonMaps::PhotonMaps(const PackedScene& scene, const RenderSettings& settings, bool causticMap,
                       const gl::Defines& variant)
    : m_settings(settings),
      m_bounds(scene.bounds),
      m_surfaceArea(scene.surfaceArea),
      m_specularBounds(scene.specularBounds),
      m_useCaustic(causticMap) {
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
    if (m_settings.estimator != "progressive") return r1;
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
    PhotonGridOptions gridOptions;
    gridOptions.cellSize = float(m_settings.gridCell);
    auto buildOne = [&](const gl::Buffer& photons, uint32_t count, PhotonMap& map, float radius) {
        // Cells about one gather radius wide keep a query within a few cells.
        PhotonGridOptions o = gridOptions;
        if (!(o.cellSize > 0)) o.cellSize = std::max(radius, 1e-30f);
        // Photons lie on surfaces: a volume grid of radius-sized cells would be mostly
        // empty, so the cell count follows the photon count instead.
        o.maxCells = std::clamp<uint32_t>(2 * count, 4096u, 1u << 24);
        gpu::GpuPhotonGrid grid = choosePhotonGrid(m_bounds, m_surfaceArea, count, o);
        m_builder->build(photons, count, grid, map);
        return grid.dims.w;
    };
    m_last.globalRadius = radiusForPass(m_r1, pass);
    m_last.causticRadius = radiusForPass(0.5f * m_r1, pass);
    m_last.globalCells = buildOne(m_tracer->globalPhotons(), t.global, m_global, m_last.globalRadius);
    m_last.stencilDropped = m_global.info.counts.z;
    if (m_useCaustic) {
        m_last.causticCells = buildOne(m_tracer->causticPhotons(), t.caustic, m_caustic, m_last.causticRadius);
        m_last.stencilDropped += m_caustic.info.counts.z;
    }
}

std::vector<MapEstimate> PhotonMaps::estimates() const {
    std::vector<MapEstimate> out;
    const bool knn = m_settings.estimator == "knn";
    auto add = [&](const PhotonMap& map, uint32_t bit, float radius) {
        MapEstimate e;
        e.map = &map;
        e.bit = bit;
        e.estimator = knn ? 0u : 1u;
        e.k = uint32_t(m_settings.k);
        e.radius = knn ? 4.0f * m_r1 : radius;
        e.coneFilter = m_settings.coneFilter;
        out.push_back(e);
    };
    if (m_useCaustic && m_last.trace.caustic > 0) add(m_caustic, ESTIMATE_CAUSTIC, m_last.causticRadius);
    if (m_last.trace.global > 0) add(m_global, ESTIMATE_GLOBAL, m_last.globalRadius);
    return out;
}

}  // namespace pf
