#include "cli/settings_flags.h"

#include <fstream>

#include "core/error.h"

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
    {"--target-error", "targetError"}, {"--photon-bounces", "photonBounces"},
    {"--grid-cell", "gridCell"},      {"--caustic-photons", "causticPhotons"},
};

bool isStringSetting(const std::string& key) {
    return key == "toneCurve" || key == "photonMap" || key == "estimator" || key == "causticMap";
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
        if (isStringSetting(key)) {
            j[key] = *v;
            continue;
        }
        nlohmann::json parsed = nlohmann::json::parse(*v, nullptr, false);
        if (parsed.is_discarded() || !parsed.is_number())
            throw SettingsError("option " + std::string(flag) + " needs a number, got '" + *v + "'");
        j[key] = parsed;
    }
    if (args.flag("--cone-filter")) j["coneFilter"] = true;
    return RenderSettings::fromJson(j);
}

std::set<std::string> settingValueFlags() {
    std::set<std::string> out = {"--settings"};
    for (const auto& [flag, key] : kSettingFlags) out.insert(flag);
    return out;
}

std::set<std::string> settingBooleanFlags() { return {"--cone-filter"}; }

}  // namespace pf::cli
