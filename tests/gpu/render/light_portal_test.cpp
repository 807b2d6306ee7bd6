// Light portals (PHOTONFARM_light_portals; render/light_table.h, lib/light_emission.glsl):
// a sun that emits through the window of a closed room instead of over the scene's
// bounding disc puts its photons where the room is, with the flux that makes the photon
// maps and the image converge to the same values: the noise changes, not the mean.
#include <gtest/gtest.h>

#include <cmath>

#include "bvh/bvh_builder.h"
#include "photons/photon_tracer.h"
#include "render/frame_constants.h"
#include "render/gpu_scene.h"
#include "render/renderer.h"
#include "scene/camera_selection.h"
#include "support/gpu_context.h"
#include "support/scene_builder.h"

namespace pf {
namespace {

constexpr float kIrradiance = 4.0f;  // W/m^2
const glm::vec3 kSun = glm::normalize(glm::vec3(-1.0f, -0.75f, 0.15f));  // the way it travels
constexpr float kHeight = 2.6f;

// A closed room of zero-thickness walls, x in [-2, 2], y in [0, 2.6], z in [-2.5, 2.5],
// every face towards the inside, with a 1 x 1 m window in the +x wall (y in [1.1, 2.1],
// z in [-0.5, 0.5]); the sun shines through it onto the floor (the whole beam lands on
// it: x from 0.53 to -0.8, z from -0.28 to 0.92). The camera stands inside.
Scene windowRoom() {
    test::SceneBuilder b;
    const uint32_t wall = b.material(test::diffuse(0.7f));
    // corner, then two edges whose cross product points into the room.
    auto face = [&](glm::vec3 c, glm::vec3 e1, glm::vec3 e2) { b.quad(c, c + e1, c + e1 + e2, c + e2, wall); };
    face({-2, 0, -2.5}, {0, 0, 5}, {4, 0, 0});             // floor
    face({-2, kHeight, -2.5}, {4, 0, 0}, {0, 0, 5});       // ceiling
    face({-2, 0, -2.5}, {4, 0, 0}, {0, kHeight, 0});       // back, z = -2.5
    face({-2, 0, 2.5}, {0, kHeight, 0}, {4, 0, 0});        // front, z = 2.5
    face({-2, 0, -2.5}, {0, kHeight, 0}, {0, 0, 5});       // left, x = -2
    face({2, 0, -2.5}, {0, 0, 5}, {0, 1.1f, 0});           // the window wall, x = 2: below,
    face({2, 2.1f, -2.5}, {0, 0, 5}, {0, kHeight - 2.1f, 0});  // above,
    face({2, 1.1f, -2.5}, {0, 0, 2}, {0, 1, 0});           // and either side of the window
    face({2, 1.1f, 0.5f}, {0, 0, 2}, {0, 1, 0});
    PunctualLight sun;
    sun.type = PunctualLight::Type::kDirectional;
    sun.name = "sun";
    sun.direction = kSun;
    sun.intensity = glm::vec3(kIrradiance);
    b.light(sun);
    b.camera({-1.7f, 1.4f, 2.2f}, {0.2f, 0.4f, -0.2f}, {0, 1, 0}, 1.0f);
    return b.build();
}

LightPortal windowPortal() {
    LightPortal p;
    p.name = "window";
    p.corner = {2, 1.1f, -0.5f};
    p.edgeU = {0, 0, 1};
    p.edgeV = {0, 1, 0};
    return p;
}

constexpr double kWindowArea = 1.0;

// The inward normal of the room's face a photon landed on (by its position).
glm::vec3 inwardNormal(const glm::vec3& p) {
    const float eps = 1e-3f;
    if (p.y < eps) return {0, 1, 0};
    if (p.y > kHeight - eps) return {0, -1, 0};
    if (p.x < -2 + eps) return {1, 0, 0};
    if (p.x > 2 - eps) return {-1, 0, 0};
    return p.z < 0 ? glm::vec3(0, 0, 1) : glm::vec3(0, 0, -1);
}

struct TracedRoom {
    uint32_t emitted = 0;
    uint32_t inside = 0;        // photons stored on the inner faces
    double directFloor = 0;     // W: first hits on the floor (all of them came through the window)
    double insideFlux = 0;      // W: every photon stored on the inner faces, all bounces
    uint32_t directFloorCount = 0;
};

// One photon pass of `photons` over the room as the renderer uploads it.
TracedRoom trace(const Scene& scene, uint32_t photons, uint32_t seed = 1) {
    test::gpuContext();
    const Bvh bvh = buildBvh(scene.positions);
    const PackedScene packed = packScene(scene, bvh);
    GpuScene gpuScene(packed);
    RenderSettings settings;
    settings.width = settings.height = 8;
    settings.seed = seed;
    gl::Buffer frame(sizeof(gpu::GpuFrame));
    frame.uploadValue(makeFrame(selectCamera(scene, -1, 1.0f), settings, packed, 0));
    frame.bindUniform(BINDING_FRAME);
    gpuScene.bind();
    PhotonTracer tracer(1 << 16, 1024, 4 * photons, packed.features.defines());
    PhotonTraceOptions options;
    options.photons = photons;
    options.maxBounces = 4;
    options.storeDirect = true;
    const PhotonTraceResult r = tracer.trace(options);
    EXPECT_EQ(r.globalDropped, 0u);
    TracedRoom out;
    out.emitted = r.emitted;
    for (const gpu::GpuPhoton& p : tracer.globalPhotons().download<gpu::GpuPhoton>(r.global)) {
        const glm::vec3 at(p.position), along(p.direction);
        if (glm::dot(along, inwardNormal(at)) >= 0) continue;  // on the outside of a wall
        ++out.inside;
        out.insideFlux += p.power.x;
        if ((glm::floatBitsToUint(p.direction.w) & PHOTON_FLAG_DIRECT) != 0 && at.y < 1e-3f) {
            out.directFloor += p.power.x;
            ++out.directFloorCount;
        }
    }
    return out;
}

}  // namespace

// The sun's direct flux on the floor is E x the window's area x cos (the window's normal
// to the sun), whether its photons come from the bounding disc (about 2 % of them
// through the window) or through the portal (all of them): the portal keeps the flux
// and takes the photons off the outside of the walls. Two overlapping portals (the
// window and its lower half) keep it too: a photon whose line crosses both carries half.
TEST(LightPortals, DirectFluxThroughTheWindowIsTheAnalyticOneWithOrWithoutPortals) {
    const double expected = kIrradiance * kWindowArea * std::abs(kSun.x);  // the window faces x
    Scene disc = windowRoom();
    Scene portal = windowRoom();
    portal.portals.push_back(windowPortal());
    Scene overlapping = portal;
    LightPortal half = windowPortal();
    half.name = "half";
    half.edgeV *= 0.5f;
    overlapping.portals.push_back(half);

    const uint32_t photons = 400'000;
    const TracedRoom a = trace(disc, photons);
    const TracedRoom b = trace(portal, photons);
    const TracedRoom c = trace(overlapping, photons);
    // From the disc: ~8000 photons on the floor, 1.1 % of binomial noise.
    ASSERT_GT(a.directFloorCount, 2000u);
    EXPECT_NEAR(a.directFloor, expected, 0.05 * expected) << a.directFloorCount << " photons";
    // Through the portal every photon lands there with the same flux: no noise to speak of.
    EXPECT_GT(b.directFloorCount, 0.99 * photons);
    EXPECT_NEAR(b.directFloor, expected, 0.005 * expected);
    EXPECT_NEAR(c.directFloor, expected, 0.01 * expected) << "a line through both portals carries half";
    // Everything stored inside, all bounces: the same flux, many more photons.
    EXPECT_NEAR(b.insideFlux, a.insideFlux, 0.05 * a.insideFlux);
    const double discFraction = double(a.inside) / a.emitted, portalFraction = double(b.inside) / b.emitted;
    EXPECT_GT(portalFraction, 10 * discFraction) << discFraction << " vs " << portalFraction;
}

// The image: the same mean with and without the portal (the photon maps carry the
// indirect light, most of what the camera sees), and far more of the emitted photons
// land where eye paths read them (photons/emission_guide.h's usefulness count).
TEST(LightPortals, ImageKeepsItsMeanAndStoresWhereTheCameraLooks) {
    test::gpuContext();
    auto render = [](const Scene& scene, const char* guide) {
        RenderSettings s;
        s.width = s.height = 32;
        s.passes = 32;
        s.photons = 32768;  // the disc's ~2 % through the window: enough for a 1 % mean
        s.emissionGuide = settingNamed<EmissionGuideMode>(guide);
        Renderer r(scene, s);
        for (int i = 0; i < s.passes; ++i) r.renderPass();
        const Image img = r.image();
        double sum = 0;
        for (float v : img.rgb) sum += v;
        const RenderStats stats = r.stats();
        EXPECT_EQ(stats.nonFiniteSamples, 0u);
        EXPECT_TRUE(stats.lastPhotonPass.usefulness.measured);
        const double useful = double(stats.lastPhotonPass.usefulness.globalUseful) /
                              std::max(1u, stats.lastPhotonPass.usefulnessOf.photons);
        return std::pair{sum / double(img.rgb.size()), useful};
    };
    Scene disc = windowRoom();
    Scene portal = windowRoom();
    portal.portals.push_back(windowPortal());
    const auto [discMean, discUseful] = render(disc, "off");
    const auto [portalMean, portalUseful] = render(portal, "off");
    const auto [guidedMean, guidedUseful] = render(portal, "auto");
    // Over seeds 1-6 portal / disc was 0.994, 0.997, 0.997, 1.002, 0.996, 1.010 (the
    // disc's mean spreads by about 0.7 %, the portal's by 0.4 %); power through the
    // window's area instead of its projected area (26 % more) moves it by 10 %.
    EXPECT_NEAR(portalMean / discMean, 1.0, 0.03);
    EXPECT_NEAR(guidedMean / discMean, 1.0, 0.03) << "the guide over the portal keeps the mean";
    // Measured: 0.0024-0.0031 of the emitted photons useful from the disc, 0.12 through
    // the portal, 0.37-0.38 through the portal with the guide.
    EXPECT_GT(portalUseful, 10 * discUseful) << discUseful << " vs " << portalUseful;
    EXPECT_GT(guidedUseful, portalUseful) << "the guide favours the part of the beam the camera sees";
}

}  // namespace pf
