#include "bench_config.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "api/render_settings.h"

#ifndef PHOTONFARM_SOURCE_DIR
#define PHOTONFARM_SOURCE_DIR "."
#endif

namespace pf::bench {
namespace {

const std::vector<std::string> kAllScenes{"furnace",  "point_over_plane", "cornell_box", "textured_plane",
                                          "thin_glass", "glass_mirror_box", "caustic_ring"};

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

int parseInt(const std::string& option, const std::string& value, int lo, int hi) {
    size_t used = 0;
    long v = 0;
    try {
        v = std::stol(value, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != value.size() || v < lo || v > hi)
        throw std::invalid_argument("photonfarm_bench: " + option + " needs an integer in " + std::to_string(lo) +
                                    ".." + std::to_string(hi) + ", got '" + value + "'");
    return int(v);
}

void checkNames(const std::string& option, const std::vector<std::string>& names,
                const std::vector<std::string>& allowed) {
    if (names.empty()) throw std::invalid_argument("photonfarm_bench: " + option + " needs at least one name");
    for (const auto& n : names)
        if (std::find(allowed.begin(), allowed.end(), n) == allowed.end())
            throw std::invalid_argument("photonfarm_bench: " + option + ": unknown '" + n + "'");
}

}  // namespace

const char* benchUsage() {
    return "usage: photonfarm_bench [--quick] [--scenes a,b] [--builders bitonic,stencil,counting]\n"
           "         [--estimators auto,sppm,progressive,knn,radius] [--width W] [--height H] [--passes N]\n"
           "         [--photons N|auto] [--caustic-photons N|auto] [--emission-guide auto|all|off] "
           "[--camera-connections auto|off|only] [--seed N] [--out DIR] [--reference-dir DIR] [--scene-dir DIR]\n"
           "         [--references-only]\n"
           "Renders each scene progressively for each builder x estimator, measures the error\n"
           "against the reference after passes 1, 2, 4, ..., N, and writes progress.csv,\n"
           "stages.csv, rates.csv and the final images to --out. Fails (exit 1) when an image\n"
           "has a non-finite pixel or misses its reference's check bounds.\n";
}

BenchConfig parseBenchConfig(int argc, char** argv, bool* help) {
    std::vector<std::string> args(argv + 1, argv + argc);
    *help = false;
    BenchConfig c;
    c.quick = std::find(args.begin(), args.end(), "--quick") != args.end();
    const std::filesystem::path source = PHOTONFARM_SOURCE_DIR;
    c.sceneDir = source / "scenes";
    c.referenceDir = source / "bench" / "references";
    if (c.quick) {
        c.scenes = {"furnace", "point_over_plane"};
        c.width = 32;
        c.height = 24;
        c.passes = 4;
        c.photons = 5000;
        c.outDir = source / "bench" / "results-quick";
    } else {
        c.scenes = kAllScenes;
        c.outDir = source / "bench" / "results";
    }
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--quick") continue;
        if (a == "--references-only") {
            c.referencesOnly = true;
            continue;
        }
        if (a == "--help" || a == "-h") {
            *help = true;
            return c;
        }
        static const std::vector<std::string> kValued{
            "--scenes", "--builders", "--estimators",      "--width",          "--height",
            "--passes", "--photons",  "--caustic-photons", "--emission-guide", "--camera-connections",
            "--seed",   "--out",      "--reference-dir",   "--scene-dir"};
        if (std::find(kValued.begin(), kValued.end(), a) == kValued.end())
            throw std::invalid_argument("photonfarm_bench: unknown option '" + a + "'");
        if (i + 1 >= args.size()) throw std::invalid_argument("photonfarm_bench: " + a + " needs a value");
        const std::string v = args[++i];
        if (a == "--scenes") c.scenes = splitList(v);
        else if (a == "--builders") c.builders = splitList(v);
        else if (a == "--estimators") c.estimators = splitList(v);
        else if (a == "--width") c.width = parseInt(a, v, 1, 4096);
        else if (a == "--height") c.height = parseInt(a, v, 1, 4096);
        else if (a == "--passes") c.passes = parseInt(a, v, 1, 1000000);
        else if (a == "--photons") c.photons = v == "auto" ? RenderSettings::kAutoPhotons : parseInt(a, v, 0, 1 << 26);
        else if (a == "--caustic-photons")
            c.causticPhotons = v == "auto" ? RenderSettings::kAutoPhotons : parseInt(a, v, 0, 1 << 26);
        else if (a == "--emission-guide") {
            const auto mode = parseSetting<EmissionGuideMode>(v);
            if (!mode)
                throw std::invalid_argument("photonfarm_bench: --emission-guide takes auto, all or off, not '" + v +
                                            "'");
            c.emissionGuide = *mode;
        } else if (a == "--camera-connections") {
            const auto mode = parseSetting<CameraConnectionsMode>(v);
            if (!mode)
                throw std::invalid_argument("photonfarm_bench: --camera-connections takes auto, off or only, not '" +
                                            v + "'");
            c.cameraConnections = *mode;
        } else if (a == "--seed") c.seed = uint32_t(parseInt(a, v, 0, 1 << 30));
        else if (a == "--out") c.outDir = v;
        else if (a == "--reference-dir") c.referenceDir = v;
        else if (a == "--scene-dir") c.sceneDir = v;
        else throw std::invalid_argument("photonfarm_bench: unknown option '" + a + "'");
    }
    checkNames("--builders", c.builders, settingNames<PhotonMapBuilderKind>());
    checkNames("--estimators", c.estimators, settingNames<Estimator>());
    if (c.scenes.empty()) throw std::invalid_argument("photonfarm_bench: --scenes needs at least one name");
    return c;
}

std::vector<int> checkpointPasses(int passes) {
    std::vector<int> out;
    for (int p = 1; p < passes; p *= 2) out.push_back(p);
    out.push_back(passes);
    return out;
}

}  // namespace pf::bench
