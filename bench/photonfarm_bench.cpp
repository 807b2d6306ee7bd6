// photonfarm_bench: speed against error (issue 4). For each scene and each photon-map
// builder x estimator it renders progressively, measures wall time, stage times,
// photons and the error against the scene's reference after passes 1, 2, 4, ..., and
// writes progress.csv, stages.csv, rates.csv, checks.csv, run.json and the final
// images into --out. bench/run turns those into the tables and plots (with the
// Mitsuba peer beside them); bench/README.md has the commands and the last results.
//
// It measures and verifies (STYLE.md rule 21): an image with a non-finite pixel, or
// one whose mean or relMSE misses its reference's bounds (references.h), fails the
// run with exit status 1, so a fast wrong result cannot pass as a fast one.
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "api/render_settings.h"
#include "bench_config.h"
#include "bench_run.h"
#include "common/log.h"
#include "gl/egl_context.h"
#include "image/image_io.h"
#include "references.h"
#include "scene/gltf_loader.h"

namespace pf::bench {
namespace {

nlohmann::json countOrAuto(int count) {
    return count == RenderSettings::kAutoPhotons ? nlohmann::json("auto") : nlohmann::json(count);
}

std::string countText(int count) { return countOrAuto(count).dump(); }

// A folder as run.json records it: relative to the source tree when inside it, so that
// a run kept in bench/last-run names no machine's paths.
std::string recordedPath(const std::filesystem::path& p) {
    const std::filesystem::path rel = std::filesystem::weakly_canonical(p).lexically_relative(
        std::filesystem::weakly_canonical(PHOTONFARM_SOURCE_DIR));
    return !rel.empty() && *rel.begin() != ".." ? rel.string() : p.string();
}

nlohmann::json configJson(const BenchConfig& c) {
    return {{"quick", c.quick},
            {"scenes", c.scenes},
            {"builders", c.builders},
            {"estimators", c.estimators},
            {"width", c.width},
            {"height", c.height},
            {"passes", c.passes},
            {"photons", countOrAuto(c.photons)},
            {"causticPhotons", countOrAuto(c.causticPhotons)},
            {"seed", c.seed},
            {"checkpoints", checkpointPasses(c.passes)},
            {"referenceDir", recordedPath(c.referenceDir)},
            {"sceneDir", recordedPath(c.sceneDir)}};
}

// The machine's 1-minute load average (Linux), recorded with the timings: on a shared
// machine other work inflates every time measured here.
double loadAverage() {
    std::ifstream in("/proc/loadavg");
    double load = std::nan("");
    in >> load;
    return load;
}

// Runs every configuration of one scene; returns the checks that failed.
int benchScene(const BenchConfig& c, const std::string& name, BenchOutputs& out, nlohmann::json& sceneLog) {
    const Scene scene = loadScene(c.sceneDir / (name + ".gltf"));
    const Reference ref = loadReference(name, scene, c.width, c.height, c.referenceDir);
    log::info("photonfarm_bench: " + name + ": reference " + ref.kindName() + " (" + ref.source + ")");
    // The reference beside the results, so that the peer and the plots use the same one.
    if (ref.kind != Reference::Kind::kNone)
        writeExr(out.imageDir.parent_path() / "references" / (name + ".exr"), ref.image,
                 {{"reference", ref.kindName()}, {"source", ref.source}});
    nlohmann::json runs = nlohmann::json::array();
    int failures = 0;
    if (c.referencesOnly) {
        sceneLog = {{"scene", name}, {"reference", ref.kindName()}, {"referenceSource", ref.source}};
        return 0;
    }
    for (const auto& builder : c.builders)
        for (const auto& estimator : c.estimators) {
            const RunSpec spec{name, builder, estimator};
            const ConfigResult r = runConfiguration(c, spec, scene, ref, out);
            failures += r.failures;
            std::cout << "  " << name << " " << builder << "/" << estimator << ": " << c.passes << " passes in "
                      << cell(r.seconds) << " s, relMSE " << cell(r.finalRelMse)
                      << (r.failures ? "  FAILED" : "") << std::endl;
            runs.push_back({{"builder", builder}, {"estimator", estimator}, {"seconds", r.seconds},
                            {"relMse", std::isfinite(r.finalRelMse) ? nlohmann::json(r.finalRelMse) : nlohmann::json()},
                            {"failures", r.failures}});
        }
    sceneLog = {{"scene", name},       {"reference", ref.kindName()}, {"referenceSource", ref.source},
                {"triangles", scene.triangleCount()}, {"runs", runs}};
    if (std::isfinite(ref.noiseFloor)) sceneLog["referenceNoise"] = ref.noiseFloor;
    return failures;
}

int benchMain(int argc, char** argv) {
    bool help = false;
    BenchConfig c;
    try {
        c = parseBenchConfig(argc, argv, &help);
    } catch (const std::invalid_argument& e) {
        std::cerr << e.what() << "\n" << benchUsage();
        return 2;
    }
    if (help) {
        std::cout << benchUsage();
        return 0;
    }
    std::filesystem::create_directories(c.outDir / "images");
    std::filesystem::create_directories(c.outDir / "references");
    auto context = gl::EglContext::create(gl::EglContext::optionsFromEnvironment());
    BenchOutputs out(c.outDir);
    out.device = context->info().renderer;
    std::cout << "photonfarm_bench: " << (c.quick ? "quick" : "full") << " run on " << out.device << ", " << c.width
              << "x" << c.height << ", " << c.passes << " passes, " << countText(c.photons) << " photons a pass (+ "
              << countText(c.causticPhotons) << " aimed at mirrors and glass where the scene has them) -> "
              << c.outDir.string() << std::endl;

    const double loadBefore = loadAverage();
    const auto t0 = std::chrono::steady_clock::now();
    int failures = 0;
    nlohmann::json scenes = nlohmann::json::array();
    for (const auto& name : c.scenes) {
        nlohmann::json sceneLog;
        failures += benchScene(c, name, out, sceneLog);
        scenes.push_back(sceneLog);
    }
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const nlohmann::json run = {{"config", configJson(c)},
                                {"device", {{"renderer", context->info().renderer},
                                            {"vendor", context->info().vendor},
                                            {"version", context->info().version},
                                            {"software", context->info().software}}},
                                {"seconds", total}, {"failures", failures},
                                {"loadAverage", {{"start", loadBefore}, {"end", loadAverage()}}},
                                {"cores", std::thread::hardware_concurrency()}, {"scenes", scenes}};
    std::ofstream(c.outDir / "run.json") << run.dump(2) << "\n";
    std::cout << "photonfarm_bench: " << cell(total) << " s, " << failures << " failed check(s); see "
              << (c.outDir / "checks.csv").string() << std::endl;
    return failures ? 1 : 0;
}

}  // namespace
}  // namespace pf::bench

int main(int argc, char** argv) {
    try {
        return pf::bench::benchMain(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "photonfarm_bench: " << e.what() << "\n";
        return 1;
    }
}
