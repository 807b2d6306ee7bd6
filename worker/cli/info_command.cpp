// photonfarm info SCENE [--json]: what the scene uses and how it will be rendered.
#include <iostream>

#include <cmath>

#include "common/args.h"
#include "cli/commands.h"
#include "cli/settings_flags.h"
#include "api/device_memory.h"
#include "bvh/bvh.h"
#include "bvh/bvh_builder.h"
#include "gl/gpu_types.h"
#include "image/environment_image.h"
#include "render/device_memory.h"
#include "render/render_plan.h"
#include "render/settings_pose.h"
#include "render/scene_packing.h"
#include "common/error.h"
#include "scene/gltf_loader.h"
#include "scene/scene_summary.h"

namespace pf::cli {
namespace {

void printText(const nlohmann::json& j) {
    std::cout << "scene: " << j.value("path", "") << "\n";
    for (const auto& [key, value] : j.items()) {
        if (key == "path" || key == "warnings" || key == "plan") continue;
        std::cout << key << ": " << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
    }
    const auto& warnings = j.contains("warnings") ? j["warnings"] : nlohmann::json::array();
    std::cout << "warnings: " << warnings.size() << "\n";
    for (const auto& w : warnings) std::cout << "  - " << w.get<std::string>() << "\n";
    if (j.contains("plan")) {
        std::cout << "plan:\n";
        for (const auto& r : j["plan"]["reasons"]) std::cout << "  - " << r.get<std::string>() << "\n";
        std::cout << "light emission:\n";
        for (const auto& l : j["plan"]["lightEmission"]) std::cout << "  - " << l["text"].get<std::string>() << "\n";
    }
}

const char* kInfoUsage =
    "usage: photonfarm info SCENE [--json] [render settings]\n"
    "  what the scene contains (triangles, materials by kind, lights, cameras, textures,\n"
    "  animations), every warning, the render plan the settings give, and how each light\n"
    "  emits its photons under them (uniformly or by its emission guide, over what, and\n"
    "  where its caustic photons go)\n"
    "  --json                     the same as one JSON object\n";

}  // namespace

int infoCommand(int argc, char** argv) {
    if (wantsHelp(argc, argv, 2)) {
        std::cout << kInfoUsage << settingsUsage();
        return kExitOk;
    }
    std::set<std::string> flags = settingBooleanFlags();
    flags.insert("--json");
    Args args(argc, argv, 2, settingValueFlags(), flags);
    if (args.positionals().size() != 1)
        throw SettingsError("usage: photonfarm info SCENE [--json] [render settings]");
    const RenderSettings settings = settingsFrom(args);
    Scene scene = loadScene(args.positionals()[0], loadOptionsFor(settings));
    applyEnvironmentSettings(scene, settings, EnvironmentFiles::kAllowed);  // and its image, if any
    nlohmann::json summary = describeScene(scene);
    summary["path"] = args.positionals()[0];
    // The scene as the renderer packs it, BVH included: the plan reads its features, and
    // the device bytes are measured, not estimated.
    const Bvh bvh = buildBvh(scene.positions);
    const PackedScene packed = packScene(scene, bvh);
    const RenderPlan plan = planRender(packed.features, settings);
    summary["plan"] = plan.toJson();
    // Which lights emit their photons through what (issue 32), a line per light.
    summary["plan"]["lightEmission"] = nlohmann::json::array();
    for (const LightEmission& e : planLightEmission(scene, packed, plan, settings))
        summary["plan"]["lightEmission"].push_back(e.toJson());
    // What the render would need on the device (no GL here: the budget is the renderer's).
    summary["deviceMemory"] = planDeviceMemory(sceneCountsOf(packed, plan), settings).toJson();
    const double bytesPerTriangle = deviceBytesPerTriangle(packed);
    summary["deviceBytesPerTriangle"] = std::round(bytesPerTriangle * 10) / 10;
    // Instanced meshes are flattened into copies: what the copies cost on the device.
    summary["instancing"]["copiedTrianglesDeviceBytes"] =
        size_t(std::llround(double(scene.instancing.copiedTriangles) * bytesPerTriangle));
    summary["deviceSceneBytes"] = {
        {"triangles", packed.triangles.size() * sizeof(gpu::GpuTriangle)},
        {"shading", packed.shading.size() * sizeof(gpu::GpuTriangleShading)},
        {"vertices", packed.vertices.size() * sizeof(gpu::GpuVertex)},
        {"bvhNodes", packed.nodes.size() * sizeof(gpu::GpuWideBvhNode)},
        {"textures", packed.texels.size() * sizeof(glm::uvec2)}};
    if (args.flag("--json")) std::cout << summary.dump(2) << "\n";
    else printText(summary);
    return kExitOk;
}

}  // namespace pf::cli
