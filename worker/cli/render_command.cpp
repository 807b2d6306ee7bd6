// photonfarm render SCENE -o OUT.exr|OUT.png [options]: a progressive render to files,
// with a progress line on stderr and, with --json, a summary of timings on stdout.
#include <chrono>
#include <fstream>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "core/error.h"
#include "core/log.h"
#include "gl/egl_context.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/gltf_loader.h"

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
    {"--grid-cell", "gridCell"},
};

bool isStringSetting(const std::string& key) {
    return key == "toneCurve" || key == "photonMap" || key == "estimator" || key == "causticMap";
}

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

nlohmann::json summaryJson(const Scene& scene, const RenderSettings& settings, const gl::DeviceInfo& device,
                           const RenderStats& stats, double loadSeconds, double renderSeconds,
                           const std::vector<std::string>& outputs) {
    nlohmann::json stages = nlohmann::json::object();
    double gpuTotal = 0;
    for (const auto& [name, t] : stats.stages) {
        stages[name] = {{"gpuMs", t.gpuMs}, {"launches", t.launches}};
        gpuTotal += t.gpuMs;
    }
    const double pixels = double(settings.width) * settings.height;
    return {
        {"scene", scene.sourcePath},
        {"sceneHash", scene.contentHash},
        {"settings", settings.toJson()},
        {"device", {{"renderer", device.renderer}, {"vendor", device.vendor}, {"version", device.version},
                    {"software", device.software}, {"platform", device.platform}, {"index", device.index}}},
        {"passes", stats.passes},
        {"samplesPerPixel", stats.passes},
        {"seconds", {{"load", loadSeconds}, {"bvhBuild", stats.bvhBuildSeconds},
                     {"upload", stats.uploadSeconds}, {"render", renderSeconds}}},
        {"gpuMs", {{"total", gpuTotal}, {"clock", stats.stageClock}, {"stages", stages}}},
        {"rays", {{"eye", stats.eyeRays}, {"shadow", stats.shadowRays},
                  {"perSecond", renderSeconds > 0 ? double(stats.eyeRays + stats.shadowRays) / renderSeconds : 0}}},
        {"samplesPerSecond", renderSeconds > 0 ? pixels * stats.passes / renderSeconds : 0},
        {"nonFiniteSamples", stats.nonFiniteSamples},
        {"gpuBytes", stats.gpuBytes},
        {"outputs", outputs},
        {"warnings", scene.warnings},
    };
}

}  // namespace

int renderCommand(int argc, char** argv) {
    std::set<std::string> valued = {"-o", "--output", "--settings", "--egl-device"};
    for (const auto& [flag, key] : kSettingFlags) valued.insert(flag);
    Args args(argc, argv, 2, valued, {"--json", "--quiet", "--half", "--gpu-validation", "--require-gpu", "--cone-filter"});
    if (args.positionals().size() != 1) throw SettingsError("usage: photonfarm render SCENE -o OUT.exr|OUT.png [options]");
    std::vector<std::string> outputs = args.values("-o");
    for (auto& o : args.values("--output")) outputs.push_back(o);
    if (outputs.empty()) throw SettingsError("photonfarm render: give an output with -o OUT.exr or -o OUT.png");
    for (const auto& o : outputs) {
        const auto ext = std::filesystem::path(o).extension().string();
        if (ext != ".exr" && ext != ".png")
            throw SettingsError("photonfarm render: output '" + o + "' must end in .exr or .png");
    }
    const RenderSettings settings = settingsFrom(args);

    const auto t0 = std::chrono::steady_clock::now();
    auto seconds = [](auto a) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count(); };
    Scene scene = loadScene(args.positionals()[0]);
    const double loadSeconds = seconds(t0);
    for (const auto& w : scene.warnings) log::warn("scene: " + w);

    auto options = gl::EglContext::optionsFromEnvironment();
    options.device = args.integer("--egl-device", options.device);
    options.validation = options.validation || args.flag("--gpu-validation");
    options.requireHardware = args.flag("--require-gpu");
    auto context = gl::EglContext::create(options);

    Renderer renderer(scene, settings);
    Progress progress(settings.passes, settings.timeLimit, !args.flag("--quiet"));
    const auto t1 = std::chrono::steady_clock::now();
    while (renderer.passes() < settings.passes) {
        renderer.renderPass();
        const double elapsed = seconds(t1);
        progress.update(renderer.passes(), elapsed);
        if (settings.timeLimit > 0 && elapsed >= settings.timeLimit) break;
    }
    const double renderSeconds = seconds(t1);
    progress.finish(renderer.passes(), renderSeconds);

    const RenderStats stats = renderer.stats();
    ImageMetadata metadata = {{"sceneHash", scene.contentHash},
                              {"settings", settings.toJson().dump()},
                              {"passes", std::to_string(stats.passes)},
                              {"renderSeconds", std::to_string(renderSeconds)},
                              {"renderer", context->info().renderer}};
    for (const auto& o : outputs) {
        if (std::filesystem::path(o).extension() == ".exr")
            writeExr(o, renderer.image(), metadata, args.flag("--half") ? ExrPixelType::kHalf : ExrPixelType::kFloat);
        else
            writePng(o, renderer.displayImage(), metadata);
    }
    if (stats.nonFiniteSamples > 0)
        log::warn("render: dropped " + std::to_string(stats.nonFiniteSamples) + " non-finite samples");
    if (args.flag("--json"))
        std::cout << summaryJson(scene, settings, context->info(), stats, loadSeconds, renderSeconds, outputs).dump(2)
                  << "\n";
    return kExitOk;
}

}  // namespace pf::cli
