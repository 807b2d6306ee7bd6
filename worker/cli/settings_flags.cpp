#include "cli/settings_flags.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "common/error.h"

namespace pf::cli {
namespace {

// Flag -> settings key; values are parsed as JSON numbers or strings so that the
// CLI goes through exactly the validation the service uses (RenderSettings::fromJson).
const std::pair<const char*, const char*> kSettingFlags[] = {
    {"--width", "width"},         {"--height", "height"},     {"--passes", "passes"},
    {"--time-limit", "timeLimit"}, {"--seed", "seed"},        {"--camera", "camera"},
    {"--max-depth", "maxDepth"},   {"--exposure", "exposure"}, {"--tone-curve", "toneCurve"},
    {"--photons", "photons"},      {"--photon-map", "photonMap"}, {"--estimator", "estimator"},
    {"--k", "k"},                  {"--radius", "radius"},     {"--alpha", "alpha"},
    {"--final-gather", "finalGather"}, {"--caustic-map", "causticMap"},
    {"--emission-guide", "emissionGuide"}, {"--camera-connections", "cameraConnections"},
    {"--target-error", "targetError"}, {"--photon-bounces", "photonBounces"},
    {"--grid-cell", "gridCell"},      {"--caustic-photons", "causticPhotons"},
    {"--time", "time"},               {"--animation", "animation"},
    {"--eye-samples-per-map", "eyeSamplesPerMap"}, {"--yfov", "yfov"},
    {"--environment", "environment"}, {"--environment-strength", "environmentStrength"},
    {"--environment-rotation", "environmentRotation"},
};

// Flags that compute a setting rather than name one.
constexpr const char* kFrameFlag = "--frame";                     // time = frame / fps
constexpr const char* kFpsFlag = "--fps";                         // default 24
constexpr const char* kCameraTransformFlag = "--camera-transform";  // "m0 ... m15" or @FILE.json
// renderPasses as "depth,normal,...": the kebab of its key like every flag (--passes is
// the pass count), and Blender's word for them ("Render Passes").
constexpr const char* kRenderPassesFlag = "--render-passes";
constexpr double kDefaultFps = 24.0;

nlohmann::json numberOf(const std::string& flag, const std::string& text) {
    nlohmann::json parsed = nlohmann::json::parse(text, nullptr, false);
    if (parsed.is_discarded() || !parsed.is_number())
        throw SettingsError("option " + flag + " needs a number, got '" + text + "'");
    return parsed;
}

// --frame N --fps F: the frame's time, N / F seconds (frame 0 at time 0).
double frameTime(const Args& args) {
    const std::string frameText = *args.value(kFrameFlag);
    const nlohmann::json frame = numberOf(kFrameFlag, frameText);
    if (!frame.is_number_integer() || frame.get<int64_t>() < 0)
        throw SettingsError("option --frame needs a whole frame number >= 0, got '" + frameText + "'");
    double fps = kDefaultFps;
    if (auto text = args.value(kFpsFlag)) {
        fps = numberOf(kFpsFlag, *text).get<double>();
        if (!std::isfinite(fps) || !(fps > 0.0) || fps > 1e6)
            throw SettingsError("option --fps needs frames per second in (0, 1e6], got '" + *text + "'");
    }
    return double(frame.get<int64_t>()) / fps;
}

// "m0 m1 ... m15" (spaces or commas), or @FILE.json holding the 16 numbers as a JSON
// array, or an object with them under "cameraTransform" or "matrix" (a glTF node).
// RenderSettings::fromJson checks the count and the matrix.
nlohmann::json cameraTransformOf(const std::string& text) {
    if (!text.empty() && text[0] == '@') {
        const std::string file = text.substr(1);
        std::ifstream in(file);
        if (!in) throw SettingsError("option --camera-transform: cannot read '" + file + "'");
        nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
        if (j.is_discarded()) throw SettingsError("option --camera-transform: '" + file + "' is not JSON");
        if (j.is_object()) {
            for (const char* key : {"cameraTransform", "matrix"})
                if (j.contains(key)) return j[key];
            throw SettingsError("option --camera-transform: '" + file +
                                "' is an object without \"cameraTransform\" or \"matrix\"");
        }
        return j;
    }
    std::string spaced = text;
    std::replace(spaced.begin(), spaced.end(), ',', ' ');
    std::istringstream in(spaced);
    nlohmann::json out = nlohmann::json::array();
    for (std::string word; in >> word;) out.push_back(numberOf("--camera-transform", word));
    return out;
}


// Settings that name a choice (api/setting_enums.h): their values go as strings.
bool isStringSetting(const std::string& key) {
    return key == "environment" ||  // a file or "r,g,b", not a choice
           std::find(std::begin(kSettingEnumKeys), std::end(kSettingEnumKeys), key) != std::end(kSettingEnumKeys);
}

// Counts that also take "auto" (RenderSettings::kAutoPhotons).
bool acceptsAuto(const std::string& key) {
    return key == "photons" || key == "causticPhotons" || key == "eyeSamplesPerMap";
}

}  // namespace

RenderSettings settingsFrom(const Args& args) {
    nlohmann::json j = nlohmann::json::object();
    if (auto file = args.value("--settings")) {
        std::ifstream in(*file);
        if (!in) throw SettingsError("cannot read settings file '" + *file + "'");
        try {
            j = nlohmann::json::parse(in);
        } catch (const nlohmann::json::exception& e) {
            throw SettingsError("settings file '" + *file + "' is not JSON: " + e.what());
        }
    }
    for (const auto& [flag, key] : kSettingFlags) {
        auto v = args.value(flag);
        if (!v) continue;
        if (isStringSetting(key) || (*v == "auto" && acceptsAuto(key))) {
            j[key] = *v;
            continue;
        }
        nlohmann::json parsed = nlohmann::json::parse(*v, nullptr, false);
        if (parsed.is_discarded() || !parsed.is_number())
            throw SettingsError("option " + std::string(flag) + " needs a number, got '" + *v + "'");
        j[key] = parsed;
    }
    if (args.value(kFrameFlag)) {
        if (args.value("--time")) throw SettingsError("give --time or --frame, not both");
        j["time"] = frameTime(args);
    } else if (args.value(kFpsFlag)) {
        throw SettingsError("option --fps needs --frame");
    }
    if (auto text = args.value(kCameraTransformFlag)) j["cameraTransform"] = cameraTransformOf(*text);
    if (auto text = args.value(kRenderPassesFlag)) {
        j["renderPasses"] = nlohmann::json::array();
        std::istringstream in(*text);
        for (std::string name; std::getline(in, name, ',');)
            if (!name.empty()) j["renderPasses"].push_back(name);
    }
    if (args.flag("--cone-filter")) j["coneFilter"] = true;
    return RenderSettings::fromJson(j);
}

std::set<std::string> settingValueFlags() {
    std::set<std::string> out = {"--settings", kFrameFlag, kFpsFlag, kCameraTransformFlag, kRenderPassesFlag};
    for (const auto& [flag, key] : kSettingFlags) out.insert(flag);
    return out;
}

std::set<std::string> settingBooleanFlags() { return {"--cone-filter"}; }

const char* settingsUsage() {
    return "render settings (api/render_settings.schema.json; defaults in README \"CLI\"):\n"
           "  --width N --height N       image size (640 x 480)\n"
           "  --passes N                 samples per pixel (16)\n"
           "  --time-limit SECONDS       stop early after this long (0: none)\n"
           "  --target-error E           stop at this estimated relMSE (0: never)\n"
           "  --seed N                   random seed (1): same seed, same image\n"
           "  --camera N                 glTF camera index (first, or a framing camera)\n"
           "  --camera-transform \"m0 .. m15\"|@FILE.json   camera-to-world pose, column-major\n"
           "  --yfov RADIANS             vertical field of view (the camera's own)\n"
           "  --time S | --frame N [--fps F]   the glTF animations at S (or N/F) seconds\n"
           "  --animation N              which glTF animation --time plays (-1: all)\n"
           "  --max-depth N              specular bounces per eye path (8)\n"
           "  --exposure STOPS --tone-curve clamp|aces   PNG tone mapping\n"
           "  --photons N|auto --caustic-photons N|auto --photon-bounces N   photons per pass (auto), bounces\n"
           "  --eye-samples-per-map N|auto   eye samples each photon map serves (auto)\n"
           "  --photon-map bitonic|stencil|counting --grid-cell SIZE   the photon map builder\n"
           "  --estimator auto|sppm|progressive|knn|radius --k N --radius R --alpha A --cone-filter\n"
           "  --final-gather N --caustic-map auto|on|off\n"
           "  --emission-guide auto|all|off  suns (all: point and spot lights too) emit where the eye reads (auto)\n"
           "  --camera-connections auto|off|only  caustic photons also connect to the camera, weighted (auto)\n"
           "  --render-passes depth,normal,position,albedo,denoisingNormal,objectIndex,materialIndex   EXR passes\n"
           "  --environment FILE|r,g,b [--environment-strength S] [--environment-rotation DEG]\n"
           "                             environment light: an equirectangular .hdr/.exr or a radiance\n"
           "                             (the scene's own, if any); strength multiplies, rotation about +y adds\n"
           "  --settings FILE.json       settings as JSON; flags override it\n";
}

}  // namespace pf::cli
