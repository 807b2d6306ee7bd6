// photonfarm render SCENE -o OUT.exr|OUT.png [options]: a progressive render to files,
// with a progress line on stderr and, with --json, a summary of timings on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <fstream>
#include <iostream>

#include "api/stop_rule.h"
#include "common/args.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "cli/settings_flags.h"
#include "common/error.h"
#include "common/log.h"
#include "gl/egl_context.h"
#include "image/environment_image.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "render/settings_pose.h"
#include "render/usefulness_shares.h"
#include "scene/gltf_loader.h"

namespace pf::cli {
namespace {

// Of the photon pass before the last: the share of its emitted photons stored where
// eye paths read each map (photons/emission_guide.h), and per guided light the useful
// stores of its regular and its aimed photons.
nlohmann::json usefulnessJson(const PhotonPassStats& p) {
    const PhotonUsefulness& u = p.usefulness;
    if (!u.measured) return nullptr;
    const UsefulShares shares = usefulShares(p);
    const uint32_t aimed = p.usefulnessOf.causticPhotons;
    nlohmann::json lights = nlohmann::json::array();
    const size_t guided = u.guideUseful.size() / 2;
    for (size_t g = 0; g < guided; ++g)
        lights.push_back({{"guidedLight", g}, {"usefulStored", u.guideUseful[g]},
                          {"usefulStoredAimed", u.guideUseful[guided + g]}});
    return {{"emitted", p.usefulnessOf.photons},
            {"emittedCaustic", aimed},
            {"globalStored", u.globalStored},
            {"globalUseful", u.globalUseful},
            {"causticStored", u.causticStored},
            {"causticUseful", u.causticUseful},
            {"globalUsefulPerEmitted", shares.global},
            {"causticUsefulPerEmitted", shares.caustic},
            {"guidedLights", lights}};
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
        {"photons", {{"emitted", stats.photonsEmitted}, {"stored", stats.photonsStored},
                     {"dropped", stats.photonsDropped},
                     {"photonPasses", stats.photonPasses},
                     {"eyeSamplesPerMap", stats.eyeSamplesPerMap},
                     {"photonWorkPerPhoton", stats.photonWorkPerPhoton},
                     {"estimator", std::string(toString(settings.estimator))},
                     {"truncatedSearches", stats.truncatedSearches},
                     {"causticEstimatesLit", stats.causticEstimatesLit},
                     {"lastPass", {{"emitted", stats.lastPhotonPass.counts.photons},
                                   {"emittedCaustic", stats.lastPhotonPass.counts.causticPhotons},
                                   {"caustic", stats.lastPhotonPass.trace.caustic},
                                   {"global", stats.lastPhotonPass.trace.global},
                                   {"causticRadius", stats.lastPhotonPass.causticRadius},
                                   {"globalRadius", stats.lastPhotonPass.globalRadius},
                                   {"causticCells", stats.lastPhotonPass.causticCells},
                                   {"globalCells", stats.lastPhotonPass.globalCells},
                                   {"stencilDropped", stats.lastPhotonPass.stencilDropped},
                                   {"retraces", stats.lastPhotonPass.trace.retraces},
                                   {"usefulness", usefulnessJson(stats.lastPhotonPass)}}}}},
        {"gpuBytes", stats.gpuBytes},
        {"deviceBytesPerTriangle", stats.deviceBytesPerTriangle},
        {"plannedDeviceBytes", stats.plannedDeviceBytes},
        {"outputs", outputs},
        {"warnings", scene.warnings},
    };
}

}  // namespace

const char* kRenderUsage =
    "usage: photonfarm render SCENE.gltf|SCENE.glb -o OUT.exr [-o OUT.png] [options]\n"
    "  -o, --output FILE          an output, .exr (linear) or .png (tone-mapped); repeatable\n"
    "  --half                     EXR as half floats\n"
    "  --json                     print a JSON summary with per-stage GPU times\n"
    "  --quiet                    no progress line\n"
    "  --egl-device N --require-gpu --gpu-validation   the EGL device; refuse llvmpipe; synchronous KHR_debug\n";

int renderCommand(int argc, char** argv) {
    if (wantsHelp(argc, argv, 2)) {
        std::cout << kRenderUsage << settingsUsage();
        return kExitOk;
    }
    std::set<std::string> valued = settingValueFlags();
    valued.insert({"-o", "--output", "--egl-device"});
    std::set<std::string> flags = settingBooleanFlags();
    flags.insert({"--json", "--quiet", "--half", "--gpu-validation", "--require-gpu"});
    Args args(argc, argv, 2, valued, flags);
    if (args.positionals().size() != 1)
        throw SettingsError("usage: photonfarm render SCENE -o OUT.exr|OUT.png [options]");
    std::vector<std::string> outputs = args.values("-o");
    for (auto& o : args.values("--output")) outputs.push_back(o);
    if (outputs.empty()) throw SettingsError("photonfarm render: give an output with -o OUT.exr or -o OUT.png");
    for (const auto& o : outputs) {
        const auto ext = std::filesystem::path(o).extension().string();
        if (ext != ".exr" && ext != ".png")
            throw SettingsError("photonfarm render: output '" + o + "' must end in .exr or .png");
    }
    const RenderSettings settings = settingsFrom(args);
    // The render passes go into the EXR (docs/render_passes.md); a PNG holds the image alone.
    if (!settings.renderPasses.empty()) {
        const auto isExr = [](const std::string& o) { return std::filesystem::path(o).extension() == ".exr"; };
        if (std::none_of(outputs.begin(), outputs.end(), isExr))
            throw SettingsError("photonfarm render: --render-passes needs an .exr output (a PNG holds the image "
                                "alone)");
        for (const auto& o : outputs)
            if (!isExr(o)) log::warn("photonfarm render: '" + o + "' holds the image alone; the render passes go to "
                                     "the EXR");
    }

    const auto t0 = std::chrono::steady_clock::now();
    auto seconds = [](auto a) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count(); };
    Scene scene = loadScene(args.positionals()[0], loadOptionsFor(settings));
    applyEnvironmentSettings(scene, settings, EnvironmentFiles::kAllowed);  // and its image, if any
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
    api::StopReason stopReason = api::StopReason::kPasses;
    float errorEstimate = std::numeric_limits<float>::quiet_NaN();
    while (renderer.passes() < settings.passes) {
        renderer.renderPass();
        const double elapsed = seconds(t1);
        progress.update(renderer.passes(), elapsed);
        // The estimate (a GPU reduction) only when the stop rule will judge it.
        std::optional<double> estimate;
        if (api::estimateDecides(settings, renderer.passes())) {
            errorEstimate = renderer.errorEstimate();
            if (std::isfinite(errorEstimate)) estimate = errorEstimate;
        }
        const api::StopReason why = api::stopAfterPass(settings, renderer.passes(), estimate, elapsed);
        if (why != api::StopReason::kNone) {
            stopReason = why;
            break;
        }
    }
    if (renderer.passes() >= 2) errorEstimate = renderer.errorEstimate();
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
    {
        nlohmann::json summary =
            summaryJson(scene, settings, context->info(), stats, loadSeconds, renderSeconds, outputs);
        summary["stopReason"] = std::string(api::toString(stopReason));
        summary["errorEstimate"] = std::isfinite(errorEstimate) ? nlohmann::json(errorEstimate) : nlohmann::json();
        summary["variant"] = nlohmann::json::object();
        for (const auto& [name, value] : renderer.variant()) summary["variant"][name] = value;
        std::cout << summary.dump(2) << "\n";
    }
    return kExitOk;
}

}  // namespace pf::cli
