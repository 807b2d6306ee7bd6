// Which passes and shader variant a render uses, chosen from what the scene has and
// what the settings ask: only what the scene can show is built or compiled (no
// caustic map without mirrors or glass, no glass code without glass, no texture
// fetch without textures, no photons without lights). `photonfarm info` prints it.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gl/shader_library.h"
#include "render/scene_packing.h"
#include "api/render_settings.h"

namespace pf {

struct RenderPlan {
    bool photons = false;      // photon tracing and the global map
    bool causticMap = false;
    uint32_t finalGather = 0;  // gather rays per eye hit
    // Punctual and directional lights emit by emission guides that learn where the eye
    // reads the maps (photons/emission_guide.h); usefulness is measured with photons.
    bool emissionGuide = false;
    // Caustic photons on Lambertian surfaces connect to the camera (photons/
    // camera_connect.comp): kCameraConnectionsOff, ...Weighted (MIS with the caustic
    // map's first-hit merge) or ...Only. Needs the caustic map estimated by SPPM (the
    // weights use each pixel's radius).
    uint32_t cameraConnections = 0;
    // Bounce rounds of the eye wavefront: settings.maxDepth where mirrors or glass can
    // continue a path, else 1 (2 with final gather: the gather rays' own round) —
    // every round past them would be an empty intersect/shade/shadow/estimate round.
    uint32_t eyeDepth = 1;
    std::string estimator;     // the estimator setting ("" without photons)
    std::string causticEstimator, globalEstimator;  // what each map uses (mapEstimator)
    gl::Defines variant;       // the #defines every pass is compiled with
    std::vector<std::string> reasons;  // one line per choice, for people
    nlohmann::json toJson() const;
};

constexpr uint32_t kCameraConnectionsOff = 0, kCameraConnectionsWeighted = 1, kCameraConnectionsOnly = 2;

RenderPlan planRender(const SceneFeatures& features, const RenderSettings& settings);

// The estimator one photon map uses under the `estimator` setting. "auto" estimates the
// caustic map of a point-lit scene (SceneFeatures::pointLit) by SPPM — its caustics are
// as sharp as the optics make them, and per-pixel radii follow the light they
// concentrate — and every other map by PPPM: an area light's caustics are blurred by its
// extent and indirect light is smooth, where one scene-wide radius does as well and
// cheaper (bench/README.md, 256x256). Any other value applies to both maps.
std::string mapEstimator(const std::string& setting, bool causticMap, bool pointLit);

// How many lights use their emission guides under the `emissionGuide` setting
// (photons/emission_guide.h), of `punctual` guided lights whose first `directional` are
// suns (LightTable's ordinals): the suns ("auto"), all of them ("all") or none ("off").
uint32_t guidedLightCount(const std::string& setting, uint32_t punctual, uint32_t directional);

}  // namespace pf
