// Caustic photons connected to the camera (photons/camera_connect.comp, lib/
// camera_connection.glsl) against the analytic answer, and the caustic map's merge
// weighted against them: a point light between a mirror floor and a diffuse ceiling,
// seen from below. With two photon bounces the only photon paths that store are light
// -> mirror -> ceiling (caustic), so the image is next-event estimation's direct light
// plus that caustic, both known in closed form: the mirror's light comes from the
// light's image below it, at the mirror's reflectance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "render/renderer.h"
#include "support/gpu_context.h"
#include "support/scene_builder.h"

namespace pf {
namespace {

constexpr float kPi = 3.14159265f;
constexpr float kCeiling = 2.0f, kAlbedo = 0.5f, kMirror = 0.8f, kIntensity = 10.0f;
const glm::vec3 kLight(0.0f, 1.0f, 0.0f);

Scene mirrorUnderCeiling() {
    test::SceneBuilder b;
    const uint32_t ceiling = b.material(test::diffuse(kAlbedo));
    Material mirror;
    mirror.baseColor = glm::vec3(kMirror);
    mirror.metallic = 1.0f;
    mirror.roughness = 0.0f;
    const uint32_t floor = b.material(mirror);
    b.quad({-20, 0, -20}, {-20, 0, 20}, {20, 0, 20}, {20, 0, -20}, floor);                      // facing up
    b.quad({-8, kCeiling, -8}, {8, kCeiling, -8}, {8, kCeiling, 8}, {-8, kCeiling, 8}, ceiling);  // facing down
    PunctualLight l;
    l.position = kLight;
    l.intensity = glm::vec3(kIntensity);
    b.light(l);
    b.camera({0.0f, 0.3f, 1.0f}, {0.0f, kCeiling, -0.6f}, {0, 0, -1}, 0.9f);
    return b.build();
}

// The ceiling's radiance at p: (albedo / pi) (E_direct + E_mirror).
double analytic(glm::vec3 p) {
    auto irradiance = [&](glm::vec3 source, double scale) {
        const glm::vec3 d = p - source;
        const double r2 = glm::dot(d, d), cosine = (kCeiling - source.y) / std::sqrt(r2);
        return scale * kIntensity * cosine / r2;
    };
    const glm::vec3 image(kLight.x, -kLight.y, kLight.z);
    return kAlbedo / kPi * (irradiance(kLight, 1.0) + irradiance(image, kMirror));
}

struct Comparison {
    double meanRatio = 0;  // render / analytic over the pixels
    double relMse = 0;
};

Comparison render(const std::string& connections, int passes) {
    test::gpuContext();
    const Scene scene = mirrorUnderCeiling();
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.passes = passes;
    s.photonBounces = 2;
    s.cameraConnections = settingNamed<CameraConnectionsMode>(connections);
    Renderer r(scene, s);
    for (int i = 0; i < passes; ++i) r.renderPass();
    const Image img = r.image();
    const Camera& cam = scene.cameras[0];
    const float t = std::tan(0.5f * cam.yfov), aspect = float(s.width) / float(s.height);
    const glm::vec3 eye(cam.worldFromCamera[3]);
    Comparison c;
    int n = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            // The pixel's centre ray to the ceiling (camera_rays.comp's mapping).
            const glm::vec3 dc((2.0f * (x + 0.5f) / s.width - 1.0f) * t * aspect,
                               (1.0f - 2.0f * (y + 0.5f) / s.height) * t, -1);
            const glm::vec3 d = glm::normalize(glm::vec3(cam.worldFromCamera * glm::vec4(dc, 0.0f)));
            const glm::vec3 p = eye + d * ((kCeiling - eye.y) / d.y);
            const double want = analytic(p), got = img.at(x, y, 1);
            c.meanRatio += got / want;
            c.relMse += (got - want) * (got - want) / (want * want);
            ++n;
        }
    c.meanRatio /= n;
    c.relMse /= n;
    std::printf("cameraConnections %s, %d passes: mean ratio %.4f, relMSE %.3g\n", connections.c_str(), passes,
                c.meanRatio, c.relMse);
    return c;
}

}  // namespace

// The connections alone carry the mirror's caustic: the image is the analytic one, its
// error all noise, falling as 1 / passes (an unbiased estimator's variance).
TEST(CameraConnections, AloneMatchTheAnalyticCaustic) {
    const Comparison four = render("only", 4), sixteen = render("only", 16);
    EXPECT_NEAR(four.meanRatio, 1.0, 0.015);
    EXPECT_NEAR(sixteen.meanRatio, 1.0, 0.01);
    EXPECT_LT(sixteen.relMse, 0.4 * four.relMse) << "error falls as 1 / passes (0.25 for 4x the passes)";
}

// Weighted against the caustic map's merge (the default): the same image, so the
// weights sum to one, with far less noise than the connections alone; the map alone
// agrees (the caustic is smooth here, so its radius blurs little).
TEST(CameraConnections, WeightedAndMergedAgreeWithTheAnalyticCaustic) {
    const Comparison weighted = render("auto", 8), alone = render("only", 8), merged = render("off", 8);
    EXPECT_NEAR(weighted.meanRatio, 1.0, 0.01);
    EXPECT_LT(weighted.relMse, 0.5 * alone.relMse);
    EXPECT_NEAR(merged.meanRatio, 1.0, 0.02);
}

}  // namespace pf
