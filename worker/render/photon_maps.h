// The photon maps of one pass (Purcell et al. 2003, §2.1–2.3): photons traced with
// the pass's seed, then the caustic and global maps built on the GPU by the chosen
// builder, with the radii their estimates use. In progressive mode the radius
// shrinks every pass as in probabilistic progressive photon mapping (Knaus & Zwicker
// 2011): r_(i+1)^2 = r_i^2 (i + alpha) / (i + 1), so bias and variance both vanish.
//
// SPPM (estimator "sppm" for both maps; the default "auto" uses it for the caustic map
// and PPPM for the global map, render_plan.h): each pixel has its own radius per map and slot
// layer (GpuSppmPixel in an SSBO that stays on the device, Hachisuka & Jensen 2009),
// seeded by its k-th nearest photon and updated by the estimate pass itself; the
// scene-wide r_1 below then only bounds the seeding search (4 r_1) and sizes the first
// pass's grid.
//
// Grids follow the photons and the radii: each map's grid spans the box of its stored
// photons (the tracer reduces it on the GPU), not the scene, and with SPPM its cells
// are sized from the radii the estimates left in the previous pass (a histogram the
// estimate pass fills; one 384-byte read-back a pass): one cell size serves all the
// queries of a map, so it is the size of least estimated work over their radii
// (render/sppm_cell_size.h), not a median that sparse pixels would set. Every walk
// stays within KNN_MAX_CELLS; a search that hits a budget is counted
// (RenderStats::truncatedSearches).
//
// Radii: the global map's starting radius r_1 holds k photons at the average surface
// density of the first pass, r_1 = sqrt(k A / (pi N_stored)); caustics gather into
// small bright regions, so the caustic map starts at r_1 / 2. kNN queries search
// within 4 r_1 (both maps), which bounds their work in sparse regions.
// Photon counts come from the PhotonBudget and may grow pass by pass ("auto"): a
// map's PPPM radius then scales by sqrt(N_0 / N_pass) besides the schedule, so that
// its estimates keep about k photons (photon_budget.h says why).
#pragma once

#include <memory>

#include "photons/emission_guide.h"
#include "photons/photon_grid.h"
#include "photons/photon_map_builder.h"
#include "photons/photon_tracer.h"
#include "render/image_bands.h"
#include "render/photon_budget.h"
#include "render/render_plan.h"
#include "render/scene_packing.h"
#include "api/render_settings.h"

namespace pf {

// What a pass's estimate pass needs of one map.
// MapEstimate::estimator: the ESTIMATOR of render/estimate.comp.
inline constexpr uint32_t kEstimatorKnn = 0, kEstimatorRadius = 1, kEstimatorSppm = 2;

struct MapEstimate {
    const PhotonMap* map = nullptr;
    uint32_t bit = 0;          // ESTIMATE_CAUSTIC or ESTIMATE_GLOBAL
    uint32_t estimator = 0;    // kEstimatorKnn, kEstimatorRadius or kEstimatorSppm
    uint32_t k = 0;
    float radius = 0;          // fixed radius, or the kNN search limit (SPPM: of its seed)
    // SPPM: the largest radius a pixel gathers with, the map's PPPM radius this pass
    // (0: none). Where a pixel's k-th nearest photon lies farther, the map is sparse
    // there and a scene-wide radius serves as well: a caustic map's spray of Fresnel
    // reflections would otherwise be gathered over the seeding limit every pass.
    float radiusCap = 0;
    // Mark the view occupancy (photons/emission_guide.h) this pass.
    bool markView = false;
    bool coneFilter = false;
    // The caustic map's first-hit merges share their paths with the camera connections
    // (RenderPlan::cameraConnections; 0 for the global map and without them).
    uint32_t cameraConnections = 0;
    // SPPM: the per-pixel statistics (GpuSppmPixel, band by band: image_bands.h) and
    // which of the two maps' halves of each band this map's are.
    const gl::Buffer* sppmPixels = nullptr;
    const gl::Buffer* sppmRadii = nullptr;  // radius histogram, SPPM_RADIUS_BINS per map
    uint32_t sppmMap = 0;                   // 0 caustic, 1 global
    uint32_t radiusBase = 0;
    float alpha = 0;
};

struct PhotonPassStats {
    PassPhotons counts;  // what the pass emitted (the budget's counts)
    PhotonTraceResult trace;
    // The radius estimates use: PPPM's schedule, the fixed radius, kNN's search limit,
    // or for SPPM the median per-pixel radius of the previous pass (0 before it).
    float causticRadius = 0, globalRadius = 0;
    float causticCellSize = 0, globalCellSize = 0;
    // PPPM's schedule this pass, whatever the estimator (SPPM's radius cap).
    float causticPppmRadius = 0, globalPppmRadius = 0;
    uint32_t causticCells = 0, globalCells = 0;
    uint32_t stencilDropped = 0;  // photons the stencil builder could not route
    // Of the last photon pass counted before this one (every pass with a guide, every
    // eighth without): which of its stored photons eye paths read
    // (photons/emission_guide.h), and what it emitted.
    PhotonUsefulness usefulness;
    PassPhotons usefulnessOf;
};

class PhotonMaps {
public:
    // From `plan`: whether caustic photons get a map of their own, and each map's
    // estimator. `slotLayers`: radiance slots per pixel (1 + final-gather rays), for
    // SPPM's state.
    // `bands`: how the image's per-pixel buffers are split (image_bands.h); SPPM's
    // statistics are laid out band by band.
    PhotonMaps(const PackedScene& scene, const RenderSettings& settings, const RenderPlan& plan,
               const gl::Defines& variant, uint32_t slotLayers = 1, const ImageBands& bands = {});

    bool hasCausticMap() const { return m_useCaustic; }
    // Traces and builds the maps for pass `pass` (0-based). Scene and frame bound.
    void build(uint32_t pass);
    // Photons pass `pass` emits as the budget plans it (caustic photons as if seen):
    // what the eye-sample schedule (eye_sample_schedule.h) scales its work by.
    uint64_t plannedEmitted(uint32_t pass) const {
        const PassPhotons c = m_budget.forPass(pass);
        return uint64_t(c.photons) + c.causticPhotons;
    }
    // The estimates of this pass, caustic map first (empty maps are left out).
    std::vector<MapEstimate> estimates() const;
    const PhotonPassStats& lastPass() const { return m_last; }
    // Whether the last pass's caustic estimates found light (GpuStats::
    // causticEstimatesLit): "auto" aims only a probe of caustic photons while not.
    void setCausticSeen(bool seen) { m_causticSeen = seen; }
    // The view occupancy the estimates mark, bound for the eye passes (emission_guide.h).
    void bindViewOccupancy() const { m_guide->bindForEstimates(); }
    // The camera moved: the guides weigh what they learned of the old view down.
    void viewChanged() { m_guide->viewChanged(); }
    // The global map's first-pass radius r_1 (0 until the first build); a resumed
    // render sets it so that its radii follow the interrupted render's schedule.
    float startRadius() const { return m_r1; }
    void setStartRadius(float r1) { m_r1 = r1; }
    // Whether either map is estimated by SPPM (render_plan.h's mapEstimator).
    bool sppm() const { return m_sppmMap[0] || m_sppmMap[1]; }
    // SPPM's per-pixel statistics: caustic map entries first, then the global map's,
    // each slotLayers * pixels long (layer-major). Zero until the first estimate.
    const gl::Buffer& sppmPixels() const { return m_sppmPixels; }
    uint32_t sppmEntriesPerMap() const { return m_sppmEntries; }
    // The statistics as floats (checkpoints), in the plain [map][layer][pixel] order
    // whatever the bands; uploadSppm() ignores a wrong size.
    std::vector<float> downloadSppm() const;
    void uploadSppm(const std::vector<float>& floats);
    // Every pixel unseeded again (a new camera sees other points: Renderer::setCamera).
    void resetSppm() { m_sppmPixels.clear(); }
    // Connects this pass's caustic light vertices to the camera of the bound frame block
    // (photons/camera_connect.comp) into cameraSplat(), cleared first; the scene must be
    // bound. Each eye pass calls it before its estimates update the SPPM radii it reads.
    void connectToCamera();
    // The pixels' camera connections of this pass, for accumulate (null without them).
    const gl::Buffer* cameraSplat() const { return m_cameraConnections ? &m_cameraSplat : nullptr; }
    uint32_t cameraConnections() const { return m_cameraConnections; }

private:
    // PPPM's radius of pass `pass` for a map whose first-pass radius is r1 and whose
    // photons this pass are `photons` times as many as in the first.
    float radiusForPass(float r1, uint32_t pass, double photons = 1.0) const;
    // The counts this pass traces: the budget's, within what the buffers may hold.
    PassPhotons countsForPass(uint32_t pass) const;
    void readSppmRadii();  // m_sppmMedian, m_sppmCell from the last estimates' histogram
    // Where entry (map, layer, pixel) of the plain order lies in the banded layout.
    size_t bandedEntry(size_t plain) const;

    RenderSettings m_settings;
    PhotonBudget m_budget;
    PassPhotons m_firstCounts;    // pass 0's counts: the radii's reference
    bool m_causticSeen = true;
    // Photons the last pass stored per photon it emitted, into the global buffer (per
    // regular photon) and the caustic one (per aimed photon, or per regular one when
    // none are aimed): to size the buffers ahead and keep "auto" within them.
    double m_globalYield = 0, m_causticYield = 0;
    Bounds m_bounds;
    Bounds m_specularBounds;
    double m_surfaceArea;
    bool m_useCaustic;
    std::unique_ptr<PhotonTracer> m_tracer;
    std::unique_ptr<EmissionGuide> m_guide;
    bool m_traced = false;      // the tracer's buffers hold a pass the guide has not learned from
    bool m_viewMarked = false;  // this pass's estimates mark the view, so the next build counts it
    PhotonUsefulness m_usefulness;  // the last count, and the counts of the pass it counted
    PassPhotons m_usefulnessOf;
    std::unique_ptr<PhotonMapBuilder> m_builder;
    PhotonMap m_caustic, m_global;
    bool m_sppmMap[2] = {false, false};  // caustic, global: estimated by SPPM
    ImageBands m_bands;
    uint32_t m_slotLayers = 1;
    uint32_t m_sppmEntries = 0;  // per map: slot layers * pixels
    gl::Buffer m_sppmPixels;     // GpuSppmPixel per (map, layer, pixel); one dummy without SPPM
    gl::Buffer m_sppmRadii;      // SPPM_RADIUS_BINS uints per map, written by the estimates
    float m_sppmMedian[2] = {0, 0};  // caustic, global: median radius of the last pass
    float m_sppmCell[2] = {0, 0};    // caustic, global: the grid cell for the next pass
    uint32_t m_cameraConnections = 0;  // RenderPlan::cameraConnections, off where bands split the image
    gl::Buffer m_cameraSplat;           // CAMERA_SPLAT_WORDS uints a pixel
    gl::ComputeProgram m_cameraConnect;
    float m_r1 = 0;  // global map's first-pass radius
    uint32_t m_pass = 0;
    PhotonPassStats m_last;
};

}  // namespace pf
