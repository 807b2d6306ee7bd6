// The render settings that choose among names (api/render_settings.h): one enum each,
// with its settings key and its wire spellings written once, here, in the order of the
// schema's "enum" list (api/render_settings.schema.json). RenderSettings reads and
// writes them through these tables; tests/unit/api/render_settings_test.cpp fails when a
// table and the schema's list differ.
//
//   toString(e)             the wire name ("sppm")
//   parseSetting<E>(name)   the value, or nullopt for a name not in the table
//   settingNamed<E>(name)   the value, or SettingsError as RenderSettings::fromJson says it
//   settingNames<E>()       every name, in order
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

namespace pf {

// toneCurve: the PNG tone curve. The values are tonemap.comp's u_curve: clamp is exact up
// to 1; ACES is the filmic fit of Narkowicz 2015 (web/tile_worker.js has the same).
enum class ToneCurve : uint32_t { kClamp = 0, kAces = 1 };
// photonMap: the photon grid builder (worker/photons/photon_map_builder.h).
enum class PhotonMapBuilderKind { kBitonic, kStencil, kCounting };
// estimator: the radiance estimate (worker/render/render_plan.h, mapEstimator). kAuto is
// a setting only: a map's estimator is one of the others.
enum class Estimator { kAuto, kSppm, kProgressive, kKnn, kRadius };
// causticMap: a separate caustic map; auto: where the scene has mirrors or glass.
enum class CausticMapMode { kAuto, kOn, kOff };
// emissionGuide: which lights emit by their emission guides (photons/emission_guide.h).
enum class EmissionGuideMode { kAuto, kAll, kOff };
// cameraConnections: caustic photons also connected to the camera (lib/camera_connection.glsl).
enum class CameraConnectionsMode { kAuto, kOff, kOnly };
// renderPasses: the extra passes written beside the image (docs/render_passes.md), each
// read at the eye ray's first hit (render/first_hit_passes.h). A list, not one choice:
// its key is not among kSettingEnumKeys (the CLI's one-word flags).
enum class RenderPass { kDepth, kNormal, kPosition, kAlbedo, kDenoisingNormal, kObjectIndex, kMaterialIndex };

template <class E>
struct SettingName {
    E value;
    std::string_view name;
};

// Each setting enum's key and names; not defined for other types.
template <class E>
struct SettingEnum;

template <>
struct SettingEnum<ToneCurve> {
    static constexpr std::string_view kKey = "toneCurve";
    static constexpr SettingName<ToneCurve> kNames[] = {{ToneCurve::kClamp, "clamp"}, {ToneCurve::kAces, "aces"}};
};

template <>
struct SettingEnum<PhotonMapBuilderKind> {
    static constexpr std::string_view kKey = "photonMap";
    static constexpr SettingName<PhotonMapBuilderKind> kNames[] = {{PhotonMapBuilderKind::kBitonic, "bitonic"},
                                                                   {PhotonMapBuilderKind::kStencil, "stencil"},
                                                                   {PhotonMapBuilderKind::kCounting, "counting"}};
};

template <>
struct SettingEnum<Estimator> {
    static constexpr std::string_view kKey = "estimator";
    static constexpr SettingName<Estimator> kNames[] = {{Estimator::kAuto, "auto"},
                                                        {Estimator::kSppm, "sppm"},
                                                        {Estimator::kProgressive, "progressive"},
                                                        {Estimator::kKnn, "knn"},
                                                        {Estimator::kRadius, "radius"}};
};

template <>
struct SettingEnum<CausticMapMode> {
    static constexpr std::string_view kKey = "causticMap";
    static constexpr SettingName<CausticMapMode> kNames[] = {
        {CausticMapMode::kAuto, "auto"}, {CausticMapMode::kOn, "on"}, {CausticMapMode::kOff, "off"}};
};

template <>
struct SettingEnum<EmissionGuideMode> {
    static constexpr std::string_view kKey = "emissionGuide";
    static constexpr SettingName<EmissionGuideMode> kNames[] = {
        {EmissionGuideMode::kAuto, "auto"}, {EmissionGuideMode::kAll, "all"}, {EmissionGuideMode::kOff, "off"}};
};

template <>
struct SettingEnum<CameraConnectionsMode> {
    static constexpr std::string_view kKey = "cameraConnections";
    static constexpr SettingName<CameraConnectionsMode> kNames[] = {{CameraConnectionsMode::kAuto, "auto"},
                                                                    {CameraConnectionsMode::kOff, "off"},
                                                                    {CameraConnectionsMode::kOnly, "only"}};
};

template <>
struct SettingEnum<RenderPass> {
    static constexpr std::string_view kKey = "renderPasses";
    static constexpr SettingName<RenderPass> kNames[] = {
        {RenderPass::kDepth, "depth"},   {RenderPass::kNormal, "normal"},
        {RenderPass::kPosition, "position"}, {RenderPass::kAlbedo, "albedo"},
        {RenderPass::kDenoisingNormal, "denoisingNormal"},
        {RenderPass::kObjectIndex, "objectIndex"}, {RenderPass::kMaterialIndex, "materialIndex"}};
};

// The keys of the one-name settings above (the CLI passes their values as strings).
inline constexpr std::string_view kSettingEnumKeys[] = {
    SettingEnum<ToneCurve>::kKey,      SettingEnum<PhotonMapBuilderKind>::kKey,
    SettingEnum<Estimator>::kKey,      SettingEnum<CausticMapMode>::kKey,
    SettingEnum<EmissionGuideMode>::kKey, SettingEnum<CameraConnectionsMode>::kKey};

template <class E, class = decltype(SettingEnum<E>::kNames)>
constexpr std::string_view toString(E value) {
    for (const SettingName<E>& n : SettingEnum<E>::kNames)
        if (n.value == value) return n.name;
    return "?";
}

template <class E>
constexpr std::optional<E> parseSetting(std::string_view name) {
    for (const SettingName<E>& n : SettingEnum<E>::kNames)
        if (n.name == name) return n.value;
    return std::nullopt;
}

template <class E>
std::vector<std::string> settingNames() {
    std::vector<std::string> out;
    for (const SettingName<E>& n : SettingEnum<E>::kNames) out.emplace_back(n.name);
    return out;
}

// The refusal of a name not in the table: `RenderSettings: /estimator must be one of
// "auto", "sppm", ..., got "fast"`.
template <class E>
std::string unknownSettingMessage(std::string_view name) {
    std::string list;
    for (const SettingName<E>& n : SettingEnum<E>::kNames)
        list += std::string(list.empty() ? "" : ", ") + "\"" + std::string(n.name) + "\"";
    return "RenderSettings: /" + std::string(SettingEnum<E>::kKey) + " must be one of " + list + ", got \"" +
           std::string(name) + "\"";
}

template <class E>
E settingNamed(std::string_view name) {
    if (std::optional<E> v = parseSetting<E>(name)) return *v;
    throw SettingsError(unknownSettingMessage<E>(name));
}

}  // namespace pf
