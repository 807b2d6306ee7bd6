// photonfarm_sweep: how cost grows (issue 4, item 7). Renders the generated sphere
// room (generated_scenes.h) at each point of three axes — photons a pass, pixels,
// triangles — with everything else held fixed, and writes the time of a pass and of
// each stage group (stage_rates.h) per point to sweep.csv. bench/report/growth.py fits
// the exponent of each stage on a log-log scale and plots it against the expected one.
// The triangle axis also writes each scene and its camera to embree/ so that
// bench/peer/embree_rays.py traces the same camera and shadow rays with Embree.
//
// | option        | default (full / --quick)                      | meaning                       |
// |---------------|-----------------------------------------------|-------------------------------|
// | --quick       | off                                           | tiny sweep (CTest BenchSweepQuick) |
// | --axes a,b    | photons,pixels,triangles                      | which axes                    |
// | --max-photons | 3000000 / 8000                                | top of the photon axis (bitonic, stencil and kNN stop at 1e6 below it) |
// | --max-side    | 4096                                          | top of the pixel axis (a square's side) |
// | --max-triangles | 10000000                                    | top of the triangle axis      |
// | --configs a,b | counting/progressive,bitonic/progressive,stencil/progressive,counting/knn | photon axis's builder/estimator pairs |
// | --passes N    | 3 / 2                                         | passes a point; the first is not timed |
// | --out DIR     | bench/results-sweep / bench/results-sweep-quick | sweep.csv, run.json, embree/ |
//
// Each point is a fresh Renderer; its first pass (first use of every shader) is left
// out, the others are averaged. Nothing is checked here beyond finite pixels: the
// error of these configurations is what photonfarm_bench measures.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "csv_writer.h"
#include "error_metrics.h"
#include "generated_scenes.h"
#include "gl/egl_context.h"
#include "render/renderer.h"
#include "scene/camera_selection.h"
#include "stage_rates.h"

#ifndef PHOTONFARM_SOURCE_DIR
#define PHOTONFARM_SOURCE_DIR "."
#endif

namespace pf::bench {
namespace {

struct SweepConfig {
    bool quick = false;
    std::vector<std::string> axes{"photons", "pixels", "triangles"};
    int maxPhotons = 3000000;
    int maxSide = 4096;
    size_t maxTriangles = 10000000;
    std::vector<std::string> configs;  // builder/estimator pairs of the photon axis; empty: all
    int passes = 3;
    std::filesystem::path outDir;
};

// One point of an axis: the scene size, image size, photons and the configuration.
struct Point {
    std::string axis;
    size_t sphereTriangles;
    int width, height, photons;
    std::string builder, estimator;
};

// The three axes. Fixed values: 2000 sphere triangles, 64x48 pixels (photon axis),
// 10000 photons (pixel axis), 256x192 pixels and 20000 photons (triangle axis, so the
// eye rays' traversal is a visible share of a pass).
std::vector<Point> axisPoints(const SweepConfig& c, const std::string& axis) {
    std::vector<Point> out;
    if (axis == "photons") {
        std::vector<int> counts = c.quick ? std::vector<int>{2000, 8000}
                                          : std::vector<int>{10000, 30000, 100000, 300000, 1000000, 3000000, 10000000};
        const std::vector<std::pair<std::string, std::string>> configs =
            c.quick ? std::vector<std::pair<std::string, std::string>>{{"counting", "progressive"},
                                                                      {"bitonic", "progressive"}}
                    : std::vector<std::pair<std::string, std::string>>{{"counting", "progressive"},
                                                                      {"bitonic", "progressive"},
                                                                      {"stencil", "progressive"},
                                                                      {"counting", "knn"}};
        for (const auto& [builder, estimator] : configs) {
            if (!c.configs.empty() &&
                std::find(c.configs.begin(), c.configs.end(), builder + "/" + estimator) == c.configs.end())
                continue;
            // On llvmpipe a pass of 3e6 photons takes minutes with the bitonic and stencil
            // builders (17 s at 3e5 with bitonic, load 12 on 2 cores): only counting goes there.
            const int cap =
                settingNamed<PhotonMapBuilderKind>(builder) == PhotonMapBuilderKind::kCounting &&
                        settingNamed<Estimator>(estimator) != Estimator::kKnn
                    ? c.maxPhotons
                    : std::min(c.maxPhotons, 1000000);
            for (int n : counts)
                if (n <= cap) out.push_back({axis, 2000, c.quick ? 32 : 64, c.quick ? 24 : 48, n, builder, estimator});
        }
    } else if (axis == "pixels") {
        // To 4096^2 (issue 17): past 2048^2 the image's buffers are processed in bands
        // on a device with 128 MiB storage blocks (render/image_bands.h).
        const std::vector<int> sides =
            c.quick ? std::vector<int>{16, 32} : std::vector<int>{64, 128, 256, 512, 1024, 2048, 4096};
        for (int side : sides)
            if (side <= c.maxSide)
                out.push_back({axis, 2000, side, side, c.quick ? 2000 : 10000, "counting", "progressive"});
    } else if (axis == "triangles") {
        const std::vector<size_t> counts =
            c.quick ? std::vector<size_t>{100, 1000}
                    : std::vector<size_t>{100, 1000, 10000, 100000, 1000000, 3000000, 10000000};
        for (size_t t : counts)
            if (t <= c.maxTriangles)
                out.push_back({axis, t, c.quick ? 32 : 256, c.quick ? 24 : 192, c.quick ? 2000 : 20000, "counting",
                               "progressive"});
    } else {
        throw std::invalid_argument("photonfarm_sweep: --axes: unknown axis '" + axis + "'");
    }
    return out;
}

const char* usage() {
    return "usage: photonfarm_sweep [--quick] [--axes photons,pixels,triangles] [--max-photons N]\n"
           "         [--max-side N] [--max-triangles N]\n"
           "         [--configs counting/progressive,bitonic/progressive,stencil/progressive,counting/knn]\n"
           "         [--passes N] [--out DIR]\n"
           "Times a pass and each stage of the generated sphere room against photons a pass,\n"
           "pixels and triangles; writes sweep.csv, run.json and embree/ (the triangle axis's\n"
           "scenes and cameras for bench/peer/embree_rays.py) to --out.\n";
}

SweepConfig parse(int argc, char** argv, bool* help) {
    std::vector<std::string> args(argv + 1, argv + argc);
    SweepConfig c;
    *help = false;
    c.quick = std::find(args.begin(), args.end(), "--quick") != args.end();
    const std::filesystem::path source = PHOTONFARM_SOURCE_DIR;
    c.outDir = source / "bench" / (c.quick ? "results-sweep-quick" : "results-sweep");
    if (c.quick) {
        c.passes = 2;
        c.maxPhotons = 8000;
    }
    auto number = [](const std::string& option, const std::string& v, long lo, long hi) {
        size_t used = 0;
        long n = 0;
        try {
            n = std::stol(v, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != v.size() || n < lo || n > hi)
            throw std::invalid_argument("photonfarm_sweep: " + option + " needs an integer in " + std::to_string(lo) +
                                        ".." + std::to_string(hi) + ", got '" + v + "'");
        return int(n);
    };
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--quick") continue;
        if (a == "--help" || a == "-h") {
            *help = true;
            return c;
        }
        if (a != "--axes" && a != "--max-photons" && a != "--max-side" && a != "--max-triangles" && a != "--passes" &&
            a != "--out" && a != "--configs")
            throw std::invalid_argument("photonfarm_sweep: unknown option '" + a + "'");
        if (i + 1 >= args.size()) throw std::invalid_argument("photonfarm_sweep: " + a + " needs a value");
        const std::string v = args[++i];
        if (a == "--axes" || a == "--configs") {
            std::vector<std::string>& list = a == "--axes" ? c.axes : c.configs;
            list.clear();
            std::stringstream in(v);
            for (std::string item; std::getline(in, item, ',');)
                if (!item.empty()) list.push_back(item);
        } else if (a == "--max-photons") c.maxPhotons = number(a, v, 1, 1 << 26);
        else if (a == "--max-side") c.maxSide = number(a, v, 16, 16384);
        else if (a == "--max-triangles") c.maxTriangles = size_t(number(a, v, 100, 100000000));
        else if (a == "--passes") c.passes = number(a, v, 2, 1000);
        else c.outDir = v;
    }
    if (c.axes.empty()) throw std::invalid_argument("photonfarm_sweep: --axes needs at least one axis");
    for (const auto& axis : c.axes) axisPoints(c, axis);  // names checked before the first render
    for (const auto& pair : c.configs)
        if (pair != "counting/progressive" && pair != "bitonic/progressive" && pair != "stencil/progressive" &&
            pair != "counting/knn")
            throw std::invalid_argument("photonfarm_sweep: --configs: unknown pair '" + pair + "'");
    return c;
}

double loadAverage() {
    std::ifstream in("/proc/loadavg");
    double load = std::nan("");
    in >> load;
    return load;
}

const std::vector<std::string> kColumns{
    "axis", "builder", "estimator", "photonsPerPass", "width", "height", "pixels", "triangles",
    "measuredPasses", "passMs", "traceMs", "buildMs", "estimateMs", "eyeMs", "eyeIntersectMs", "shadowMs",
    "otherMs", "bvhBuildMs", "photonsStoredPerPass", "photonsDroppedPerPass", "eyeRaysPerPass",
    "shadowRaysPerPass", "eyeRaysPerS", "shadowRaysPerS", "bestPassMs", "bestEyeIntersectMs", "bestShadowMs",
    "bestEyeRaysPerS", "bestShadowRaysPerS", "nonFinitePixels", "loadAverage", "device", "stageClock",
    "deviceBytesPerTriangle", "plannedDeviceMB", "maxRssMB"};

// The process's peak resident memory so far (getrusage): host copies of the scene and,
// on llvmpipe, the device buffers too. A peak, not the point's own: the axes run from
// small to large, so it is the largest point's so far.
double maxRssMB() {
    struct rusage u {};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;  // KiB on Linux
}

// The scene and camera of one triangle-axis point for Embree: raw float32 triangles
// (9 per triangle, world space) and a JSON file with the camera and the light.
void exportForEmbree(const std::filesystem::path& dir, const std::string& name, const Scene& scene,
                     const Renderer& renderer, const Point& p, double eyeRaysPerS, double shadowRaysPerS,
                     double bestEyeRaysPerS, double bestShadowRaysPerS, uint64_t eyeRays, uint64_t shadowRays) {
    std::filesystem::create_directories(dir);
    {
        std::ofstream tri(dir / (name + ".f32"), std::ios::binary);
        for (const glm::vec3& v : scene.positions) tri.write(reinterpret_cast<const char*>(&v[0]), 3 * sizeof(float));
    }
    const Camera& cam = renderer.camera();
    nlohmann::json m = nlohmann::json::array();
    for (int col = 0; col < 4; ++col)
        m.push_back({cam.worldFromCamera[col][0], cam.worldFromCamera[col][1], cam.worldFromCamera[col][2],
                     cam.worldFromCamera[col][3]});
    const float aspect = cam.aspectRatio > 0 ? cam.aspectRatio : float(p.width) / float(p.height);
    const nlohmann::json j = {
        {"triangles", scene.triangleCount()},
        {"width", p.width},
        {"height", p.height},
        {"worldFromCameraColumns", m},
        {"tanHalfFov", std::tan(0.5 * double(cam.yfov))},
        {"aspect", aspect},
        {"light", {scene.lights.at(0).position.x, scene.lights.at(0).position.y, scene.lights.at(0).position.z}},
        {"sceneScale", glm::length(scene.bounds.extent())},
        {"photonfarm", {{"eyeRaysPerPass", eyeRays}, {"shadowRaysPerPass", shadowRays},
                        {"eyeRaysPerS", eyeRaysPerS}, {"shadowRaysPerS", shadowRaysPerS},
                        {"bestEyeRaysPerS", bestEyeRaysPerS}, {"bestShadowRaysPerS", bestShadowRaysPerS}}}};
    std::ofstream(dir / (name + ".json")) << j.dump(2) << "\n";
}

StageGroups minus(const StageGroups& a, const StageGroups& b) {
    StageGroups d;
    d.traceMs = a.traceMs - b.traceMs;
    d.buildMs = a.buildMs - b.buildMs;
    d.estimateMs = a.estimateMs - b.estimateMs;
    d.shadowMs = a.shadowMs - b.shadowMs;
    d.eyeMs = a.eyeMs - b.eyeMs;
    d.outputMs = a.outputMs - b.outputMs;
    d.otherMs = a.otherMs - b.otherMs;
    d.eyeIntersectMs = a.eyeIntersectMs - b.eyeIntersectMs;
    return d;
}

// Renders one point; returns its non-finite pixel count (the only check here).
uint64_t runPoint(const SweepConfig& c, const Point& p, const std::string& device, CsvWriter& csv) {
    const Scene scene = sphereRoom(p.sphereTriangles);
    RenderSettings s;
    s.width = p.width;
    s.height = p.height;
    s.passes = c.passes;
    s.photons = p.photons;
    s.causticPhotons = 0;  // the room has no mirror or glass
    s.photonMap = settingNamed<PhotonMapBuilderKind>(p.builder);
    s.estimator = settingNamed<Estimator>(p.estimator);
    s.seed = 1;
    Renderer renderer(scene, s);
    renderer.renderPass();  // first use of every shader and buffer: not timed
    const RenderStats first = renderer.stats();
    // Each timed pass on its own too: the best pass (least disturbed by other work on a
    // shared machine) gives the ray rates compared with Embree's best repeat.
    RenderStats previous = first;
    double wallMs = 0, bestPassMs = 1e300, bestEyeMs = 1e300, bestShadowMs = 1e300;
    for (int pass = 1; pass < c.passes; ++pass) {
        const auto t0 = std::chrono::steady_clock::now();
        renderer.renderPass();
        const RenderStats now = renderer.stats();  // waits for the GPU
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const StageGroups d = minus(groupStages(now.stages), groupStages(previous.stages));
        wallMs += ms;
        bestPassMs = std::min(bestPassMs, ms);
        bestEyeMs = std::min(bestEyeMs, d.eyeIntersectMs);
        bestShadowMs = std::min(bestShadowMs, d.shadowMs);
        previous = now;
    }
    const RenderStats& last = previous;
    const int n = c.passes - 1;
    const StageGroups g = minus(groupStages(last.stages), groupStages(first.stages));
    const double eyeRays = double(last.eyeRays - first.eyeRays) / n,
                 shadowRays = double(last.shadowRays - first.shadowRays) / n;
    const double eyeRate = g.eyeIntersectMs > 0 ? eyeRays * n / (g.eyeIntersectMs * 1e-3) : 0.0;
    const double shadowRate = g.shadowMs > 0 ? shadowRays * n / (g.shadowMs * 1e-3) : 0.0;
    const double bestEyeRate = bestEyeMs > 0 ? eyeRays / (bestEyeMs * 1e-3) : 0.0;
    const double bestShadowRate = bestShadowMs > 0 ? shadowRays / (bestShadowMs * 1e-3) : 0.0;
    const uint64_t nonFinite = countNonFinite(renderer.image());
    csv.row({p.axis, p.builder, p.estimator, cell(p.photons), cell(p.width), cell(p.height), cell(p.width * p.height),
             cell(uint64_t(scene.triangleCount())), cell(n), cell(wallMs / n), cell(g.traceMs / n), cell(g.buildMs / n),
             cell(g.estimateMs / n), cell(g.eyeMs / n), cell(g.eyeIntersectMs / n), cell(g.shadowMs / n),
             cell(g.otherMs / n), cell(last.bvhBuildSeconds * 1e3),
             cell(double(last.photonsStored - first.photonsStored) / n),
             cell(double(last.photonsDropped - first.photonsDropped) / n), cell(eyeRays), cell(shadowRays),
             cell(eyeRate), cell(shadowRate), cell(bestPassMs), cell(bestEyeMs), cell(bestShadowMs), cell(bestEyeRate),
             cell(bestShadowRate), cell(nonFinite), cell(loadAverage()), device, last.stageClock,
             cell(last.deviceBytesPerTriangle), cell(double(last.plannedDeviceBytes) / double(1 << 20)),
             cell(maxRssMB())});
    std::cout << "  " << p.axis << " " << p.builder << "/" << p.estimator << " photons " << p.photons << ", "
              << p.width << "x" << p.height << ", " << scene.triangleCount() << " triangles: " << cell(wallMs / n)
              << " ms a pass" << (nonFinite ? "  NON-FINITE PIXELS" : "") << std::endl;
    if (p.axis == "triangles")
        exportForEmbree(c.outDir / "embree", "room_" + std::to_string(scene.triangleCount()), scene, renderer, p,
                        eyeRate, shadowRate, bestEyeRate, bestShadowRate, uint64_t(eyeRays), uint64_t(shadowRays));
    return nonFinite;
}

int sweepMain(int argc, char** argv) {
    bool help = false;
    SweepConfig c;
    try {
        c = parse(argc, argv, &help);
    } catch (const std::invalid_argument& e) {
        std::cerr << e.what() << "\n" << usage();
        return 2;
    }
    if (help) {
        std::cout << usage();
        return 0;
    }
    std::filesystem::create_directories(c.outDir);
    auto context = gl::EglContext::create(gl::EglContext::optionsFromEnvironment());
    const std::string device = context->info().renderer;
    CsvWriter csv(c.outDir / "sweep.csv", kColumns);
    std::cout << "photonfarm_sweep: " << (c.quick ? "quick" : "full") << " on " << device << " -> "
              << c.outDir.string() << std::endl;
    const double loadBefore = loadAverage();
    const auto start = std::chrono::steady_clock::now();
    uint64_t nonFinite = 0;
    for (const auto& axis : c.axes)
        for (const Point& p : axisPoints(c, axis)) nonFinite += runPoint(c, p, device, csv);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const nlohmann::json run = {{"quick", c.quick}, {"axes", c.axes}, {"maxPhotons", c.maxPhotons},
                                {"passes", c.passes}, {"device", device}, {"seconds", seconds},
                                {"loadAverage", {{"start", loadBefore}, {"end", loadAverage()}}},
                                {"cores", std::thread::hardware_concurrency()}, {"nonFinitePixels", nonFinite}};
    std::ofstream(c.outDir / "run.json") << run.dump(2) << "\n";
    std::cout << "photonfarm_sweep: " << cell(seconds) << " s" << std::endl;
    if (nonFinite) std::cerr << "photonfarm_sweep: " << nonFinite << " non-finite pixels (see sweep.csv)\n";
    return nonFinite ? 1 : 0;
}

}  // namespace
}  // namespace pf::bench

int main(int argc, char** argv) {
    try {
        return pf::bench::sweepMain(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "photonfarm_sweep: " << e.what() << "\n";
        return 1;
    }
}
