// Render settings: the one set of knobs the CLI, the worker and (later) the server
// read, validated in one place. The JSON form is described by
// api/render_settings.schema.json; tests/unit/api/render_settings_test.cpp fails when
// this table and the schema drift apart. The string choices are enums, their names in
// api/setting_enums.h.
//
// | key        | type    | default | meaning                                   | limit        |
// |------------|---------|---------|-------------------------------------------|--------------|
// | width      | integer | 640     | image width in pixels                     | 1 .. 16384   |
// | height     | integer | 480     | image height in pixels                    | 1 .. 16384   |
// | passes     | integer | 16      | progressive passes (one sample per pixel) | 1 .. 1000000 |
// | timeLimit  | number  | 0       | stop after this many seconds; 0: no limit | 0 .. 604800  |
// | seed       | integer | 1       | random seed: same seed, same image        | 0 .. 2^32-1  |
// | camera     | integer | -1      | glTF camera index; -1: first or framing   | -1 .. 65535  |
// | maxDepth   | integer | 8       | specular bounces an eye path may take     | 1 .. 64      |
// | exposure   | number  | 0       | PNG exposure in stops                     | -20 .. 20    |
// | toneCurve  | string  | "clamp" | PNG tone curve: "clamp" or "aces"         |              |
// | photons    | integer or "auto" | "auto" | photons emitted per pass; 0: direct only; auto: render/photon_budget.h | 0 .. 2^26 |
// | photonMap  | string  | "counting" | grid builder: bitonic|stencil|counting |              |
// | estimator  | string  | "auto"  | auto (the plan: SPPM caustics, PPPM global) | sppm (per-pixel radii) | progressive (PPPM) | knn | radius |  |
// | k          | integer | 32      | photons per kNN estimate                  | 1 .. 64      |
// | radius     | number  | 0       | initial/fixed gather radius; 0: from k    | 0 .. 1e30    |
// | alpha      | number  | 0.7     | SPPM/PPPM radius shrink (Hachisuka & Jensen 2009; Knaus & Zwicker 2011) | 0.05 .. 1 |
// | finalGather| integer | 0       | gather rays per eye hit; 0: map directly  | 0 .. 64      |
// | coneFilter | boolean | false   | cone-filter the density estimate          |              |
// | causticMap | string  | "auto"  | auto | on | off: separate caustic map     |              |
// | emissionGuide | string | "auto" | auto: directional lights emit where the eye reads the maps (photons/emission_guide.h); all: point and spot lights too; off: uniformly | |
// | cameraConnections | string | "auto" | auto: caustic photons on diffuse surfaces also connect to the camera, weighted against the caustic map (lib/camera_connection.glsl); off: the map alone; only: the connections alone where they reach | |
// | targetError| number  | 0       | stop at this estimated relMSE; 0: never   | 0 .. 1       |
// | photonBounces | integer | 16   | bounces a photon may take                 | 1 .. 64      |
// | causticPhotons | integer or "auto" | "auto" | photons aimed at mirrors/glass a pass; 0: none; auto: half of photons, 100000 at least | 0 .. 2^26 |
// | gridCell   | number  | 0       | photon grid cell size; 0: chosen          | 0 .. 1e30    |
// | eyeSamplesPerMap | integer or "auto" | "auto" | eye samples per pixel each photon map serves; auto: render/eye_sample_schedule.h; SPPM maps take 1 | 1 .. 16 |
// | time       | number? | absent  | animation time in seconds; absent/null: the scene at rest | 0 .. 1e9 |
// | animation  | integer | -1      | glTF animation index; -1: every animation together | -1 .. 65535 |
// | cameraTransform | 16 numbers? | absent | camera-to-world, column-major (a glTF node matrix): replaces the camera's pose, keeps its projection | rigid, uniform scale |
// | yfov       | number? | absent  | vertical field of view, radians: replaces the camera's (a zoomed interactive view); absent: the camera's own | 0.001 .. 3.1 |
// | renderPasses | array of strings | [] | extra EXR passes at the first hit: depth, normal, position, albedo, denoisingNormal, objectIndex, materialIndex (docs/render_passes.md); []: the image alone | each once |
// | environment | string | ""      | environment light: "" the scene's own (PHOTONFARM_lights_environment) or none; "r,g,b" a constant radiance, W/(m^2 sr); else an equirectangular image file (.hdr, .exr) where the render runs (photonfarm render; farm workers take colours only) | 4096 characters |
// | environmentStrength | number | 1 | multiplies the environment's strength (the scene's or environment's) | 0 .. 1e6 |
// | environmentRotation | number | 0 | degrees about +y added to the environment's rotation (docs/environment_light.md) | -3600 .. 3600 |
//
// A frame of a batch is one set of settings: a `camera` index, a `cameraTransform`, or
// a `time` (with `animation`). An `animation` index beyond the scene's is a SceneError
// when the scene is loaded (LoadOptions::pose), not a settings error: settings do not
// know the scene.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/setting_enums.h"

namespace pf {

struct RenderSettings {
    // `photons` and `causticPhotons` hold this for "auto": counts chosen per pass by
    // the photon budget (worker/render/photon_budget.h).
    static constexpr int kAutoPhotons = -1;

    int width = 640;
    int height = 480;
    int passes = 16;
    double timeLimit = 0.0;
    uint32_t seed = 1;
    int camera = -1;
    int maxDepth = 8;
    float exposure = 0.0f;
    ToneCurve toneCurve = ToneCurve::kClamp;
    int photons = kAutoPhotons;
    PhotonMapBuilderKind photonMap = PhotonMapBuilderKind::kCounting;
    Estimator estimator = Estimator::kAuto;
    int k = 32;
    double radius = 0.0;
    double alpha = 0.7;
    int finalGather = 0;
    bool coneFilter = false;
    CausticMapMode causticMap = CausticMapMode::kAuto;
    EmissionGuideMode emissionGuide = EmissionGuideMode::kAuto;
    CameraConnectionsMode cameraConnections = CameraConnectionsMode::kAuto;
    double targetError = 0.0;
    int photonBounces = 16;
    int causticPhotons = kAutoPhotons;
    double gridCell = 0.0;
    int eyeSamplesPerMap = kAutoPhotons;  // kAutoPhotons: "auto", from the counted work
    std::optional<double> time;                          // seconds; nullopt: at rest
    int animation = -1;                                  // -1: all animations together
    std::optional<std::array<double, 16>> cameraTransform;  // column-major camera-to-world
    std::optional<double> yfov;                             // radians; nullopt: the camera's own
    std::vector<RenderPass> renderPasses;                   // in the order given; each once

    bool wants(RenderPass pass) const;
    // The environment light (docs/environment_light.md), over the scene's: applied by
    // the worker's side (worker/image/environment_image.h applyEnvironmentSettings).
    std::string environment;           // "": the scene's; "r,g,b": a colour; else an image file
    double environmentStrength = 1.0;  // times the environment's strength
    double environmentRotation = 0.0;  // degrees about +y, added to its rotation

    // Reads the keys present over the defaults. Unknown keys, wrong types and values
    // outside the limits raise SettingsError naming the key (as a JSON pointer).
    static RenderSettings fromJson(const nlohmann::json& json);
    // Every key; time, cameraTransform and yfov only when set (absent means unset).
    nlohmann::json toJson() const;
    // Raises SettingsError for a value outside its limit.
    void validate() const;
    // The most photons a pass emits from the lights: `photons`, or for "auto" its
    // ceiling, twice the pixels within [4096, 2^22] (worker/render/photon_budget.h).
    // What a server's photon limit is held against.
    int mostPhotonsPerPass() const;
    // `environment` as a constant colour ("r,g,b": three finite numbers >= 0), nullopt
    // where it names a file (or is empty). A malformed colour ("1,2", "1,-1,0") is a
    // SettingsError from validate().
    std::optional<std::array<double, 3>> environmentColour() const;
};

}  // namespace pf
