// photonfarm info SCENE [--json]: what the scene uses and how it will be rendered.
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/error.h"
#include "scene/gltf_loader.h"
#include "scene/scene_summary.h"

namespace pf::cli {
namespace {

void printText(const nlohmann::json& j) {
    std::cout << "scene: " << j.value("path", "") << "\n";
    for (const auto& [key, value] : j.items()) {
        if (key == "path" || key == "warnings") continue;
        std::cout << key << ": " << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
    }
    const auto& warnings = j.contains("warnings") ? j["warnings"] : nlohmann::json::array();
    std::cout << "warnings: " << warnings.size() << "\n";
    for (const auto& w : warnings) std::cout << "  - " << w.get<std::string>() << "\n";
}

}  // namespace

int infoCommand(int argc, char** argv) {
    Args args(argc, argv, 2, {}, {"--json"});
    if (args.positionals().size() != 1) throw SettingsError("usage: photonfarm info SCENE [--json]");
    Scene scene = loadScene(args.positionals()[0]);
    nlohmann::json summary = describeScene(scene);
    summary["path"] = args.positionals()[0];
    if (args.flag("--json")) std::cout << summary.dump(2) << "\n";
    else printText(summary);
    return kExitOk;
}

}  // namespace pf::cli
