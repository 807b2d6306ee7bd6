#include "references.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "scene/camera_selection.h"

namespace pf::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Sub-pixel samples per axis for the analytic point-light image: the renderer's
// camera rays are jittered uniformly over each pixel (a box filter).
constexpr int kSubSamples = 8;

// Check bounds per kind, about 3-5x the worst seen in the runs recorded in
// bench/README.md at any checkpoint. Analytic answers are exact, so only noise and the
// photon map's bias separate a correct render from them (the furnace's density
// estimate is about 1% low at 5000 photons a pass; the point light's direct light is
// exact up to pixel jitter). photonfarm references are estimates themselves, and the
// non-progressive estimators keep their bias (up to 3% in the mean, relMSE 0.05 at one
// pass at 96x72).
constexpr double kFurnaceMeanDeviation = 0.02, kFurnaceRelMse = 0.01;
constexpr double kPointLightMeanDeviation = 0.01, kPointLightRelMse = 0.001;
constexpr double kImageMeanDeviation = 0.10, kImageRelMse = 0.25;
// Independent references (Mitsuba's particle tracer over its mask): the same bounds
// in relMSE; the mean of the masked pixels is checked more tightly.
constexpr double kIndependentMeanDeviation = 0.05, kIndependentRelMse = 0.25;

bool has(const nlohmann::json& j, const char* key) { return j.contains(key) && j[key].is_number(); }

}  // namespace

const char* Reference::kindName() const {
    switch (kind) {
        case Kind::kAnalytic: return "analytic";
        case Kind::kImage: return "photonfarm";
        case Kind::kIndependent: return "independent";
        default: return "none";
    }
}

Image furnaceReference(double radiance, int width, int height) {
    Image img;
    img.width = width;
    img.height = height;
    img.rgb.assign(size_t(width) * height * 3, float(radiance));
    return img;
}

// L = rho / pi * E with irradiance E = I cos(theta) / r^2 = I d / r^3 at a point of
// the plane at distance r from a light at height d above it. I (W/sr), d and rho come
// from the file's extras, not from the loaded scene, so that a unit error of the
// loader (candela / 683) shows as an error of the render. Camera rays come from the
// same camera selection the renderer uses; rays that miss the plane see black.
Image pointOverPlaneReference(const Scene& scene, double intensityWattsPerSr, double lightHeight,
                              double albedo, int width, int height) {
    if (scene.lights.size() != 1 || scene.lights[0].type != PunctualLight::Type::kPoint)
        throw std::invalid_argument("pointOverPlaneReference(): the scene needs exactly one point light");
    const double planeY = scene.bounds.min.y;
    const double d = lightHeight;
    const glm::dvec3 lightPosition(scene.lights[0].position.x, planeY + d, scene.lights[0].position.z);
    const Camera camera = selectCamera(scene, -1, float(width) / float(height));
    const double tanHalf = std::tan(0.5 * double(camera.yfov)), aspect = double(width) / height;
    const glm::dmat4 worldFromCamera(camera.worldFromCamera);
    const glm::dvec3 origin = glm::dvec3(worldFromCamera * glm::dvec4(0, 0, 0, 1));

    Image img;
    img.width = width;
    img.height = height;
    img.rgb.assign(size_t(width) * height * 3, 0.0f);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            glm::dvec3 sum(0.0);
            for (int sy = 0; sy < kSubSamples; ++sy)
                for (int sx = 0; sx < kSubSamples; ++sx) {
                    const double jx = (sx + 0.5) / kSubSamples, jy = (sy + 0.5) / kSubSamples;
                    const double nx = (x + jx) / width * 2.0 - 1.0, ny = 1.0 - (y + jy) / height * 2.0;
                    const glm::dvec3 dirCamera = glm::normalize(glm::dvec3(nx * tanHalf * aspect, ny * tanHalf, -1.0));
                    const glm::dvec3 dir = glm::normalize(glm::dmat3(worldFromCamera) * dirCamera);
                    if (dir.y >= 0.0) continue;
                    const double t = (planeY - origin.y) / dir.y;
                    if (t <= 0.0) continue;
                    const glm::dvec3 p = origin + t * dir;
                    const double r = glm::length(lightPosition - p);
                    sum += glm::dvec3(albedo * intensityWattsPerSr * d / (kPi * r * r * r));
                }
            sum /= double(kSubSamples * kSubSamples);
            for (int c = 0; c < 3; ++c) img.rgb[(size_t(y) * width + x) * 3 + c] = float(sum[c]);
        }
    return img;
}

Reference loadReference(const std::string& sceneName, const Scene& scene, int width, int height,
                        const std::filesystem::path& referenceDir) {
    Reference ref;
    const nlohmann::json extras = nlohmann::json::parse(scene.extrasJson, nullptr, false);
    if (extras.is_object() && has(extras, "expectedRadiance") && has(extras, "albedo") && has(extras, "emission")) {
        const double radiance = extras["expectedRadiance"];
        ref.kind = Reference::Kind::kAnalytic;
        ref.source = "analytic furnace: e/(1-a) = " + std::to_string(radiance) + " everywhere";
        ref.image = furnaceReference(radiance, width, height);
        ref.maxMeanDeviation = kFurnaceMeanDeviation;
        ref.maxRelMse = kFurnaceRelMse;
        return ref;
    }
    if (extras.is_object() && has(extras, "intensityWattsPerSr") && has(extras, "height") && has(extras, "albedo")) {
        ref.kind = Reference::Kind::kAnalytic;
        ref.source = "analytic point light over a Lambertian plane: rho I d / (pi r^3), " +
                     std::to_string(kSubSamples * kSubSamples) + " samples a pixel";
        ref.image = pointOverPlaneReference(scene, extras["intensityWattsPerSr"], extras["height"],
                                            extras["albedo"], width, height);
        ref.maxMeanDeviation = kPointLightMeanDeviation;
        ref.maxRelMse = kPointLightRelMse;
        return ref;
    }
    const std::filesystem::path file = referenceDir / (sceneName + ".exr");
    if (!std::filesystem::exists(file)) {
        ref.source = "no reference: " + file.string() + " does not exist (run bench/make-references)";
        return ref;
    }
    Image img = readImage(file);
    if (img.width != width || img.height != height) {
        ref.source = "no reference: " + file.string() + " is " + std::to_string(img.width) + "x" +
                     std::to_string(img.height) + ", the benchmark renders " + std::to_string(width) + "x" +
                     std::to_string(height) + " (run bench/make-references with that size)";
        return ref;
    }
    ref.kind = Reference::Kind::kImage;
    ref.source = file.string();
    ref.image = std::move(img);
    ref.maxMeanDeviation = kImageMeanDeviation;
    ref.maxRelMse = kImageRelMse;
    std::ifstream sidecar(referenceDir / (sceneName + ".json"));
    const nlohmann::json about = sidecar ? nlohmann::json::parse(sidecar, nullptr, false) : nlohmann::json();
    if (about.is_object() && about.value("independent", false)) {
        ref.kind = Reference::Kind::kIndependent;
        ref.source = file.string() + " (" + about.value("method", std::string("independent renderer")) + ")";
        ref.maxMeanDeviation = kIndependentMeanDeviation;
        ref.maxRelMse = kIndependentRelMse;
        if (about.contains("noiseEstimate") && about["noiseEstimate"].is_number())
            ref.noiseFloor = about["noiseEstimate"].get<double>();
    }
    return ref;
}

}  // namespace pf::bench
