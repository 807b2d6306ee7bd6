// Which passes and shader variant a render uses, chosen from what the scene has and
// what the settings ask: only what the scene can show is built or compiled (no
// caustic map without mirrors or glass, no glass code without glass, no texture
// fetch without textures, no photons without lights). `photonfarm info` prints it.
#pragma once

#include <optional>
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
    std::optional<Estimator> estimator;  // the estimator setting (none without photons)
    // What each map uses (mapEstimator), never kAuto; none without the map.
    std::optional<Estimator> causticEstimator, globalEstimator;
    gl::Defines variant;       // the #defines every pass is compiled with
    std::vector<std::string> reasons;  // one line per choice, for people
    nlohmann::json toJson() const;
};

constexpr uint32_t kCameraConnectionsOff = 0, kCameraConnectionsWeighted = 1, kCameraConnectionsOnly = 2;

RenderPlan planRender(const SceneFeatures& features, const RenderSettings& settings);

// The estimator one photon map uses under the `estimator` setting. kAuto estimates the
// caustic map of a point-lit scene (SceneFeatures::pointLit) by SPPM — its caustics are
// as sharp as the optics make them, and per-pixel radii follow the light they
// concentrate — and every other map by PPPM: an area light's caustics are blurred by its
// extent and indirect light is smooth, where one scene-wide radius does as well and
// cheaper (bench/README.md, 256x256). Any other value applies to both maps.
Estimator mapEstimator(Estimator setting, bool causticMap, bool pointLit);

// How many lights use their emission guides under the `emissionGuide` setting
// (photons/emission_guide.h), of `punctual` guided lights whose first `directional` are
// suns (LightTable's ordinals): the suns (kAuto), all of them (kAll) or none (kOff).
uint32_t guidedLightCount(EmissionGuideMode setting, uint32_t punctual, uint32_t directional);

// How one light emits its photons under a plan (issue 32: `photonfarm info` says which
// lights emit through what): over what its photons leave it (a point light's sphere of
// directions, a spot's cone, a sun's emission disc or its light portals, an area
// light's triangles),
// uniformly or by its emission guide, and where its caustic photons go.
struct LightEmission {
    std::string type;        // "point", "spot", "directional" or "emissive" (a material's triangles)
    std::string name;        // the light's, or the emissive material's
    std::string strength;    // intensity (W/sr, W/m^2) or emission, as loaded (glTF's cd and lux / 683)
    double power = 0;        // luminance-weighted W the light table selects by (a sun's: through the scene)
    double photonShare = 0;  // of the emitted photons (its selection probability; 0 without photons)
    bool guided = false;     // its photons (regular and aimed) by its emission guides
    std::string emission;    // how its photons leave it
    // A directional light's light portals (Scene::portals) it emits through, by name;
    // empty: over the scene's emission disc.
    std::vector<std::string> portals;
    // "aimed" (at the mirrors' and glass' bounding sphere), "regular" (caustic photons are
    // its regular photons that reach a mirror or glass first), "global" (no caustic map:
    // they are stored in the global map), "none" (no mirror or glass, or no photons).
    std::string causticPhotons;
    std::string caustic;     // the same for people ("" with "none")
    std::string line() const;  // one line: type 'name' (strength, power, share): emission; caustic
    nlohmann::json toJson() const;
};

// One entry per punctual light of the scene (in its order, zero-power ones included),
// then one per emissive material, as the renderer would emit them under `plan` and
// `settings` (the light table's guide ordinals, the photon budget, the specular bounds).
std::vector<LightEmission> planLightEmission(const Scene& scene, const PackedScene& packed, const RenderPlan& plan,
                                             const RenderSettings& settings);

}  // namespace pf
