// photonfarm_stability: the hard cases of issue 4 (item 6) with their error against
// the unscaled or the analytic answer, one row each in stability.csv:
//  - scaled scenes: the furnace x 1e-3 and x 1e4 against e/(1-a) = 2, and the Cornell
//    box x 1e-3 and x 1e4 against the unscaled render (same seed, same photons);
//  - translated scenes (issue 20): scenes/cornell_box_at_1e3, _1e5, _1e7 (the box,
//    camera included, at survey coordinates (t, t/2, -t)) against the untranslated
//    render, same seed: float noise only, relMSE < 1e-3 and the mean within 0.5 %; and
//    scenes/two_rooms_far (a second room 1e5 away) against the room alone, at the same
//    fixed radius (the far room's area would widen the automatic one);
//  - photon clusters: a closed Lambertian sphere lit only by a spot of 0.06 rad at its
//    centre, aimed behind the camera. Every photon's first hit falls in one small spot
//    (stored there when a final gather needs direct photons: the whole direct map in a
//    few grid cells). In a sphere the light reflected by any patch reaches every patch
//    equally, so every wall the camera sees has L = a^2 Phi / (pi A (1 - a)) (A the
//    tessellated sphere's area, Phi the spot's flux);
//  - grazing light: a floor under a directional light at 0.3 down to 1e-4 rad of
//    elevation, L = rho E sin(elevation) / pi;
//  - light against a wall: scenes/point_over_plane.gltf with the light lowered from
//    1 m to 1e-2 and 1e-3 m over the plane; each pixel's exact box-filtered radiance
//    is rho I Omega / (pi A_pixel), Omega the solid angle of its footprint seen from
//    the light (the camera looks straight down, so footprints are rectangles).
//
// | option    | default (full / --quick)                            | meaning |
// |-----------|-----------------------------------------------------|---------|
// | --quick   | off                                                 | 24x18, 2 passes, 4000 photons (CTest BenchStabilityQuick) |
// | --out DIR | bench/results-stability / bench/results-stability-quick | stability.csv, run.json, images/ |
//
// Fails (exit 1) on a non-finite pixel or sample, or when a case with a bound misses it
// (bounds: stabilityCases() below; cases whose error is noise-dominated have none).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <iostream>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "csv_writer.h"
#include "error_metrics.h"
#include "generated_scenes.h"
#include "gl/egl_context.h"
#include "image/image_io.h"
#include "references.h"
#include "render/renderer.h"
#include "scene/camera_selection.h"
#include "scene/gltf_loader.h"

#ifndef PHOTONFARM_SOURCE_DIR
#define PHOTONFARM_SOURCE_DIR "."
#endif

namespace pf::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct StabilityConfig {
    bool quick = false;
    int width = 64, height = 48, passes = 16, photons = 20000;
    std::filesystem::path outDir, sceneDir;
};

struct Rendered {
    Image image;
    RenderStats stats;
    double seconds = 0;
};

Rendered render(const Scene& scene, RenderSettings s) {
    Renderer r(scene, s);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < s.passes; ++i) r.renderPass();
    Rendered out;
    out.image = r.image();
    out.stats = r.stats();
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

double imageMean(const Image& img) {
    double s = 0;
    for (float v : img.rgb) s += v;
    return img.rgb.empty() ? 0.0 : s / double(img.rgb.size());
}

// The uniform image of an analytic constant radiance.
Image constantImage(double radiance, int width, int height) { return furnaceReference(radiance, width, height); }

// Flux of a glTF spot as photonfarm models it (shaders/lib/lights.glsl spotAttenuation):
// I times the integral over the cone of ((cos - cosOuter) / (cosInner - cosOuter))^2
// clamped to [0, 1], the scale's denominator at least 1e-3 as in the shader.
double spotFlux(const PunctualLight& l) {
    const double co = double(float(std::cos(l.outerConeAngle))), ci = double(float(std::cos(l.innerConeAngle)));
    const double width = std::max(1e-3, ci - co);
    // int_{co}^{1} min(1, (c - co)/width)^2 dc
    const double ramp = std::min(1.0, co + width) - co;
    const double inRamp = ramp * ramp * ramp / (3.0 * width * width);
    const double full = std::max(0.0, 1.0 - (co + width));
    return 2.0 * kPi * double(l.intensity.x) * (inRamp + full);
}

double triangleArea(const Scene& s) {
    double a = 0;
    for (size_t t = 0; t < s.triangleCount(); ++t) {
        const glm::dvec3 p0(s.positions[3 * t]), p1(s.positions[3 * t + 1]), p2(s.positions[3 * t + 2]);
        a += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
    }
    return a;
}

// Box-filtered radiance of a Lambertian plane (y = planeY) under a point light at
// height d, exact per pixel: the integral of d / r^3 over the pixel's footprint is the
// solid angle the footprint subtends at the light. Needs a camera looking straight
// down with its image axes along x and z (point_over_plane's).
Image pointLightExact(const Scene& scene, double intensity, double albedo, int width, int height) {
    const double planeY = scene.bounds.min.y;
    const glm::dvec3 light(scene.lights.at(0).position);
    const double d = light.y - planeY;
    const Camera camera = selectCamera(scene, -1, float(width) / float(height));
    const double tanHalf = std::tan(0.5 * double(camera.yfov)), aspect = double(width) / height;
    const glm::dmat4 m(camera.worldFromCamera);
    const glm::dvec3 origin(m * glm::dvec4(0, 0, 0, 1));
    auto footprint = [&](double px, double py) {  // image-plane point (pixels) to the plane
        const double nx = px / width * 2.0 - 1.0, ny = 1.0 - py / height * 2.0;
        const glm::dvec3 dir = glm::dmat3(m) * glm::dvec3(nx * tanHalf * aspect, ny * tanHalf, -1.0);
        if (dir.y >= 0) throw std::runtime_error("pointLightExact(): a pixel corner misses the plane");
        return origin + dir * ((planeY - origin.y) / dir.y) - light;  // relative to the light's foot
    };
    auto F = [&](double x, double z) { return std::atan(x * z / (d * std::sqrt(x * x + z * z + d * d))); };
    Image img;
    img.width = width;
    img.height = height;
    img.rgb.assign(size_t(width) * height * 3, 0.0f);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::dvec3 a = footprint(x, y), b = footprint(x + 1, y + 1), c = footprint(x + 1, y);
            // Axis-aligned footprint: corners share x or z (within rounding).
            const bool xAligned = std::abs(a.x - c.x) < 1e-9 * (1 + std::abs(a.x));
            const bool zAligned = std::abs(a.z - c.z) < 1e-9 * (1 + std::abs(a.z));
            if (!xAligned && !zAligned)
                throw std::runtime_error("pointLightExact(): the camera does not look straight down");
            const double x1 = std::min(a.x, b.x), x2 = std::max(a.x, b.x), z1 = std::min(a.z, b.z),
                         z2 = std::max(a.z, b.z);
            const double omega = F(x2, z2) - F(x1, z2) - F(x2, z1) + F(x1, z1);
            const double v = albedo * intensity * omega / (kPi * (x2 - x1) * (z2 - z1));
            for (int ch = 0; ch < 3; ++ch) img.rgb[(size_t(y) * width + x) * 3 + ch] = float(v);
        }
    return img;
}

// One hard case: how to render it, what it is compared with, and its bounds.
struct Case {
    std::string group, name, reference;
    std::function<Scene()> scene;
    std::function<Image(const Scene&, const StabilityConfig&)> expected;  // analytic, or empty
    std::string sameAs;          // else: the name of the case whose image is the answer
    std::string unscaled;        // scaled scenes: the unscaled case, compared with too
    bool leaveOutPeak = false;   // also compare without the peak (compareOutsidePeak)
    int finalGather = 0;
    std::string estimator = "progressive";
    double radius = 0;                       // 0: automatic
    double maxMeanDeviation = std::nan("");  // NaN: no bound (noise-dominated)
    double maxRelMse = std::nan("");         // NaN: no bound
};

std::vector<Case> stabilityCases(const StabilityConfig& c) {
    const auto file = [dir = c.sceneDir](const std::string& name) { return loadScene(dir / (name + ".gltf")); };
    std::vector<Case> cases;
    // Scaled scenes. Furnace: analytic at every scale.
    for (float k : {1.0f, 1e-3f, 1e4f}) {
        Case x{"scaled scene", "furnace x" + cell(double(k)), "analytic e/(1-a) = 2"};
        x.scene = [file, k] { return scaledScene(file("furnace"), k); };
        if (k != 1.0f) x.unscaled = "furnace x1";
        x.expected = [](const Scene&, const StabilityConfig& cf) { return constantImage(2.0, cf.width, cf.height); };
        x.maxMeanDeviation = c.quick ? 0.1 : 0.03;
        cases.push_back(x);
    }
    {
        Case x{"scaled scene", "cornell_box x1", "itself"};
        x.scene = [file] { return file("cornell_box"); };
        cases.push_back(x);
    }
    for (float k : {1e-3f, 1e4f}) {
        Case x{"scaled scene", "cornell_box x" + cell(double(k)), "cornell_box x1 (same seed)"};
        x.scene = [file, k] { return scaledScene(file("cornell_box"), k); };
        x.sameAs = x.unscaled = "cornell_box x1";
        x.maxMeanDeviation = 0.02;
        cases.push_back(x);
    }
    // Translated scenes: the loader re-centres them near the camera (scene_origin.h).
    for (const char* t : {"1e3", "1e5", "1e7"}) {
        Case x{"translated scene", std::string("cornell_box at ") + t, "cornell_box x1 (same seed)"};
        x.scene = [file, t] { return file(std::string("cornell_box_at_") + t); };
        x.sameAs = "cornell_box x1";
        x.maxMeanDeviation = 0.005;
        x.maxRelMse = 1e-3;
        cases.push_back(x);
    }
    {
        Case x{"translated scene", "cornell_box alone, radius 0.05", "itself"};
        x.scene = [file] { return file("cornell_box"); };
        x.radius = 0.05;
        cases.push_back(x);
        Case y{"translated scene", "two rooms 1e5 apart, radius 0.05", "cornell_box alone (same seed, radius)"};
        y.scene = [file] { return file("two_rooms_far"); };
        y.sameAs = x.name;
        y.radius = 0.05;
        y.maxMeanDeviation = 0.005;
        y.maxRelMse = 1e-3;
        cases.push_back(y);
    }
    // Photon clusters: the narrow spot in an integrating sphere.
    const float albedo = 0.5f;
    auto sphere = [albedo] { return integratingSphere(1.0f, albedo, 64, 0.06f, 0.03f, 50.0f); };
    auto sphereAnswer = [albedo](const Scene& s, const StabilityConfig& cf) {
        const double a = albedo, phi = spotFlux(s.lights.at(0)), area = triangleArea(s);
        return constantImage(a * a * phi / (kPi * area * (1.0 - a)), cf.width, cf.height);
    };
    for (const std::string estimator : {"progressive", "radius", "knn"})
        for (int gather : {0, 4}) {
            Case x{"photon cluster", "spot in sphere, " + estimator + (gather ? ", final gather 4" : ""),
                   "analytic a^2 Phi / (pi A (1-a))"};
            x.scene = sphere;
            x.expected = sphereAnswer;
            x.estimator = estimator;
            x.finalGather = gather;
            x.maxMeanDeviation = c.quick ? 0.5 : 0.15;
            cases.push_back(x);
        }
    // Grazing light.
    for (float elevation : {0.3f, 1e-2f, 1e-3f, 1e-4f}) {
        Case x{"grazing light", "elevation " + cell(double(elevation)) + " rad", "analytic rho E sin(e) / pi"};
        x.scene = [elevation] { return floorUnderDirectionalLight(elevation, 3.0f, 0.8f); };
        x.expected = [](const Scene& s, const StabilityConfig& cf) {
            const PunctualLight& l = s.lights.at(0);
            return constantImage(0.8 * double(l.intensity.x) * double(-l.direction.y) / kPi, cf.width, cf.height);
        };
        x.maxMeanDeviation = 0.01;
        cases.push_back(x);
    }
    // Light against a wall.
    for (double height : {1.0, 1e-2, 1e-3}) {
        Case x{"light against a wall", "point light " + cell(height) + " m over the plane",
               "analytic rho I Omega / (pi A_pixel)"};
        x.scene = [file, height] {
            Scene s = file("point_over_plane");
            s.lights.at(0).position.y = float(double(s.bounds.min.y) + height);
            return s;
        };
        x.expected = [](const Scene& s, const StabilityConfig& cf) {
            const nlohmann::json extras = nlohmann::json::parse(s.extrasJson);
            return pointLightExact(s, extras.at("intensityWattsPerSr"), extras.at("albedo"), cf.width, cf.height);
        };
        x.leaveOutPeak = true;
        if (height >= 1.0) x.maxMeanDeviation = 0.01;  // lower: one pixel's jitter dominates the mean
        cases.push_back(x);
    }
    return cases;
}

// The comparison without the peak: where the answer's largest pixel is over 100x its
// median (a light against a wall), the pixels above 1% of that largest one are left
// out. Under such a light one pixel holds most of the image's mean, and a jittered
// estimate of it needs about (pixel / distance)^2 samples, so the mean ratio there is
// noise; the rest of the image says whether the render is right.
struct OutsidePeak {
    ImageComparison e;
    uint64_t excluded = 0;
};

OutsidePeak compareOutsidePeak(const Image& image, const Image& expected) {
    std::vector<float> values;
    for (size_t i = 0; i < expected.rgb.size(); i += 3) values.push_back(expected.rgb[i]);
    std::vector<float> sorted = values;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const float median = sorted[sorted.size() / 2];
    const float largest = *std::max_element(values.begin(), values.end());
    const float limit = largest > 100.0f * median ? 0.01f * largest : std::numeric_limits<float>::infinity();
    Image a, b;
    a.width = b.width = 1;
    for (size_t p = 0; p < values.size(); ++p) {
        if (values[p] > limit) continue;
        for (int c = 0; c < 3; ++c) {
            a.rgb.push_back(image.rgb[3 * p + c]);
            b.rgb.push_back(expected.rgb[3 * p + c]);
        }
    }
    a.height = b.height = int(a.rgb.size() / 3);
    OutsidePeak o;
    o.excluded = values.size() - a.rgb.size() / 3;
    o.e = compareImages(a, b);
    return o;
}

const std::vector<std::string> kColumns{"group",
                                        "case",
                                        "estimator",
                                        "finalGather",
                                        "width",
                                        "height",
                                        "passes",
                                        "photonsPerPass",
                                        "reference",
                                        "expectedMean",
                                        "mean",
                                        "meanRatio",
                                        "relMse",
                                        "rmse",
                                        "peakPixelsLeftOut",
                                        "meanRatioOutsidePeak",
                                        "relMseOutsidePeak",
                                        "unscaled",
                                        "meanRatioToUnscaled",
                                        "relMseToUnscaled",
                                        "nonFinitePixels",
                                        "nonFiniteSamples",
                                        "photonsStored",
                                        "seconds",
                                        "maxMeanDeviation",
                                        "maxRelMse",
                                        "ok"};

const char* usage() {
    return "usage: photonfarm_stability [--quick] [--out DIR] [--scene-dir DIR]\n"
           "Renders the hard cases (scaled and translated scenes, photon clusters, grazing light, a light\n"
           "against a wall) and writes their error against the unscaled or analytic answer\n"
           "to stability.csv in --out. Exit 1 on a non-finite pixel or a missed bound.\n";
}

int stabilityMain(int argc, char** argv) {
    StabilityConfig c;
    const std::filesystem::path source = PHOTONFARM_SOURCE_DIR;
    c.sceneDir = source / "scenes";
    std::vector<std::string> args(argv + 1, argv + argc);
    c.quick = std::find(args.begin(), args.end(), "--quick") != args.end();
    c.outDir = source / "bench" / (c.quick ? "results-stability-quick" : "results-stability");
    if (c.quick) {
        c.width = 24;
        c.height = 18;
        c.passes = 2;
        c.photons = 4000;
    }
    for (size_t i = 0; i < args.size(); ++i) {
        if (args[i] == "--quick") continue;
        if (args[i] == "--help" || args[i] == "-h") {
            std::cout << usage();
            return 0;
        }
        if ((args[i] == "--out" || args[i] == "--scene-dir") && i + 1 < args.size()) {
            (args[i] == "--out" ? c.outDir : c.sceneDir) = args[i + 1];
            ++i;
            continue;
        }
        std::cerr << "photonfarm_stability: unknown option or missing value '" << args[i] << "'\n" << usage();
        return 2;
    }
    std::filesystem::create_directories(c.outDir / "images");
    auto context = gl::EglContext::create(gl::EglContext::optionsFromEnvironment());
    const std::string device = context->info().renderer;
    CsvWriter csv(c.outDir / "stability.csv", kColumns);
    std::cout << "photonfarm_stability: " << (c.quick ? "quick" : "full") << " on " << device << ", " << c.width
              << "x" << c.height << ", " << c.passes << " passes, " << c.photons << " photons a pass -> "
              << c.outDir.string() << std::endl;
    std::ifstream loadIn("/proc/loadavg");
    double loadBefore = std::nan("");
    loadIn >> loadBefore;
    const auto t0 = std::chrono::steady_clock::now();
    std::map<std::string, Image> images;
    int failures = 0;
    for (const Case& k : stabilityCases(c)) {
        const Scene scene = k.scene();
        RenderSettings s;
        s.width = c.width;
        s.height = c.height;
        s.passes = c.passes;
        s.photons = c.photons;
        s.estimator = settingNamed<Estimator>(k.estimator);
        s.finalGather = k.finalGather;
        s.radius = k.radius;
        s.seed = 1;
        const Rendered r = render(scene, s);
        images[k.name] = r.image;
        Image expected;
        if (k.expected) expected = k.expected(scene, c);
        else if (!k.sameAs.empty()) expected = images.at(k.sameAs);
        ImageComparison e;
        e.nonFinite = countNonFinite(r.image);
        double expectedMean = std::nan("");
        OutsidePeak outside;
        if (!expected.rgb.empty()) {
            e = compareImages(r.image, expected);
            expectedMean = imageMean(expected);
            if (k.leaveOutPeak) outside = compareOutsidePeak(r.image, expected);
            else outside.e = e;
        } else {
            e.relMse = e.rmse = e.meanRatio = std::nan("");
            outside.e = e;
        }
        ImageComparison toUnscaled;
        toUnscaled.relMse = toUnscaled.meanRatio = std::nan("");
        if (!k.unscaled.empty()) toUnscaled = compareImages(r.image, images.at(k.unscaled));
        bool ok = e.nonFinite == 0 && r.stats.nonFiniteSamples == 0;
        if (std::isfinite(k.maxMeanDeviation)) ok = ok && std::abs(e.meanRatio - 1.0) <= k.maxMeanDeviation;
        if (std::isfinite(k.maxRelMse)) ok = ok && e.relMse <= k.maxRelMse;
        failures += ok ? 0 : 1;
        csv.row({k.group,
                 k.name,
                 k.estimator,
                 cell(k.finalGather),
                 cell(c.width),
                 cell(c.height),
                 cell(c.passes),
                 cell(c.photons),
                 k.reference,
                 cell(expectedMean),
                 cell(imageMean(r.image)),
                 cell(e.meanRatio),
                 cell(e.relMse),
                 cell(e.rmse),
                 cell(outside.excluded),
                 cell(outside.e.meanRatio),
                 cell(outside.e.relMse),
                 k.unscaled,
                 cell(toUnscaled.meanRatio),
                 cell(toUnscaled.relMse),
                 cell(e.nonFinite),
                 cell(r.stats.nonFiniteSamples),
                 cell(r.stats.photonsStored),
                 cell(r.seconds),
                 cell(k.maxMeanDeviation),
                 cell(k.maxRelMse),
                 ok ? "ok" : "FAIL"});
        std::string file = k.name;
        for (char& ch : file)
            if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '_';
        writeExr(c.outDir / "images" / (file + ".exr"), r.image, {{"case", k.name}});
        std::cout << "  " << k.group << ": " << k.name << ": mean ratio " << cell(e.meanRatio) << ", relMSE "
                  << cell(e.relMse) << (ok ? "" : "  FAILED") << std::endl;
    }
    std::ifstream loadOut("/proc/loadavg");
    double loadAfter = std::nan("");
    loadOut >> loadAfter;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const nlohmann::json run = {{"quick", c.quick}, {"width", c.width}, {"height", c.height}, {"passes", c.passes},
                                {"photons", c.photons}, {"device", device}, {"seconds", seconds},
                                {"failures", failures}, {"loadAverage", {{"start", loadBefore}, {"end", loadAfter}}},
                                {"cores", std::thread::hardware_concurrency()}};
    std::ofstream(c.outDir / "run.json") << run.dump(2) << "\n";
    std::cout << "photonfarm_stability: " << cell(seconds) << " s, " << failures << " failed case(s)" << std::endl;
    return failures ? 1 : 0;
}

}  // namespace
}  // namespace pf::bench

int main(int argc, char** argv) {
    try {
        return pf::bench::stabilityMain(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "photonfarm_stability: " << e.what() << "\n";
        return 1;
    }
}
