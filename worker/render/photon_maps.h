// The photon maps of one pass (Purcell et al. 2003, §2.1–2.3): photons traced with
// the pass's seed, then the caustic and global maps built on the GPU by the chosen
// builder, with the radii their estimates use. In progressive mode the radius
// shrinks every pass as in probabilistic progressive photon mapping (Knaus & Zwicker
// 2011): r_(i+1)^2 = r_i^2 (i + alpha) / (i + 1), so bias and variance both vanish.
//
// Radii: the global map's starting radius r_1 holds k photons at the average surface
// density of the first pass, r_1 = sqrt(k A / (pi N_stored)); caustics gather into
// small bright regions, so the caustic map starts at r_1 / 2. kNN queries search
// within 4 r_1 (both maps), which bounds their work in sparse regions.
#pragma once

#include <memory>

#include "photons/photon_grid.h"
#include "photons/photon_map_builder.h"
#include "photons/photon_tracer.h"
#include "render/scene_packing.h"
#include "api/render_settings.h"

namespace pf {

// What a pass's estimate pass needs of one map.
struct MapEstimate {
    const PhotonMap* map = nullptr;
    uint32_t bit = 0;          // ESTIMATE_CAUSTIC or ESTIMATE_GLOBAL
    uint32_t estimator = 0;    // 0 kNN, 1 fixed radius
    uint32_t k = 0;
    float radius = 0;          // fixed radius, or the kNN search limit
    bool coneFilter = false;
};

struct PhotonPassStats {
    PhotonTraceResult trace;
    float causticRadius = 0, globalRadius = 0;
    uint32_t causticCells = 0, globalCells = 0;
    uint32_t stencilDropped = 0;  // photons the stencil builder could not route
};

class PhotonMaps {
public:
    // `causticMap`: whether to keep caustic photons in a map of their own (RenderPlan).
    PhotonMaps(const PackedScene& scene, const RenderSettings& settings, bool causticMap,
               const gl::Defines& variant);

    bool hasCausticMap() const { return m_useCaustic; }
    // Traces and builds the maps for pass `pass` (0-based). Scene and frame bound.
    void build(uint32_t pass);
    // The estimates of this pass, caustic map first (empty maps are left out).
    std::vector<MapEstimate> estimates() const;
    const PhotonPassStats& lastPass() const { return m_last; }
    // The global map's first-pass radius r_1 (0 until the first build); a resumed
    // render sets it so that its radii follow the interrupted render's schedule.
    float startRadius() const { return m_r1; }
    void setStartRadius(float r1) { m_r1 = r1; }

private:
    float radiusForPass(float r1, uint32_t pass) const;

    RenderSettings m_settings;
    Bounds m_bounds;
    Bounds m_specularBounds;
    double m_surfaceArea;
    bool m_useCaustic;
    std::unique_ptr<PhotonTracer> m_tracer;
    std::unique_ptr<PhotonMapBuilder> m_builder;
    PhotonMap m_caustic, m_global;
    float m_r1 = 0;  // global map's first-pass radius
    uint32_t m_pass = 0;
    PhotonPassStats m_last;
};

}  // namespace pf
