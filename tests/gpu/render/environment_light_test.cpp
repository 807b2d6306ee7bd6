// The environment light (Scene::environment; lib/environment_light.glsl, render/light_table.h):
// radiance from infinity seen by escaping eye rays, sampled by next-event estimation and
// emitting photons over a disc that covers the scene. Analytic cases: a convex diffuse
// object of albedo a under a constant sky L has radiance a L (it sees only the sky); an
// albedo-1 scene of any shape under it has radiance L everywhere (the white furnace),
// its inner faces lit mostly by photons; and the first-hit photon flux on a closed convex
// object is pi L times its area.
#include <gtest/gtest.h>

#include <cmath>

#include "bvh/bvh_builder.h"
#include "photons/photon_tracer.h"
#include "render/frame_constants.h"
#include "render/gpu_scene.h"
#include "render/renderer.h"
#include "scene/camera_selection.h"
#include "support/gpu_context.h"
#include "support/render_image.h"
#include "support/scene_builder.h"

namespace pf {
namespace {

const glm::vec3 kSky(1.0f, 0.5f, 0.25f);  // W/(m^2 sr)

EnvironmentLight constantSky(glm::vec3 radiance, float strength = 1.0f) {
    EnvironmentLight e;
    e.color = radiance;
    e.strength = strength;
    return e;
}

RenderSettings small(int w, int h, int passes, int photons) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.passes = passes;
    s.photons = photons;
    return s;
}

double channelMean(const Image& img, int c) {
    double sum = 0;
    for (size_t i = 0; i < img.rgb.size() / 3; ++i) sum += img.rgb[3 * i + c];
    return sum / double(img.rgb.size() / 3);
}

// A solid unit cube of albedo `albedo` at the origin, under a constant sky, seen from
// `eye` with a field of view of `yfov`.
Scene cubeUnderSky(float albedo, glm::vec3 eye, glm::vec3 target, float yfov) {
    test::SceneBuilder b;
    b.box(glm::vec3(-0.5f), glm::vec3(0.5f), b.material(test::diffuse(albedo)), test::SceneBuilder::Facing::kOutward);
    b.camera(eye, target, {0, 1, 0}, yfov);
    Scene scene = b.build();
    scene.environment = constantSky(kSky);
    return scene;
}

// An open box (floor and four walls of zero thickness, no lid), white, under the sky;
// the camera looks in from above, seeing the inside, the outside and the sky.
Scene openBox(float albedo) {
    test::SceneBuilder b;
    const uint32_t white = b.material(test::diffuse(albedo));
    auto face = [&](glm::vec3 c, glm::vec3 e1, glm::vec3 e2) { b.quad(c, c + e1, c + e1 + e2, c + e2, white); };
    face({-1, 0, -1}, {0, 0, 2}, {2, 0, 0});  // floor, facing up
    face({-1, 0, -1}, {2, 0, 0}, {0, 1, 0});  // z = -1
    face({-1, 0, 1}, {0, 1, 0}, {2, 0, 0});   // z = 1
    face({-1, 0, -1}, {0, 1, 0}, {0, 0, 2});  // x = -1
    face({1, 0, -1}, {0, 0, 2}, {0, 1, 0});   // x = 1
    b.camera({0.3f, 3.0f, 2.2f}, {0, 0.2f, 0}, {0, 1, 0}, 0.9f);
    Scene scene = b.build();
    scene.environment = constantSky(kSky);
    return scene;
}

}  // namespace

// Escaping camera rays see the sky's radiance, and a convex diffuse object filling the
// view has a L (next-event estimation alone: its photons never come back to it).
TEST(EnvironmentLight, TheSkyAndAConvexObjectUnderItAreAnalytic) {
    const float albedo = 0.5f;
    // Looking away from the cube: only the sky.
    const Image sky = test::renderImage(cubeUnderSky(albedo, {0, 0, 3}, {0, 0, 6}, 0.8f), small(8, 8, 1, 0));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(channelMean(sky, c), kSky[c], 1e-5 * kSky[c]);
    // Close to a face, which fills the view; with photons and without.
    for (int photons : {0, 20000}) {
        SCOPED_TRACE(photons);
        const Image face = test::renderImage(cubeUnderSky(albedo, {0.1f, 0.05f, 1.2f}, {0, 0, 0}, 0.5f),
                                             small(16, 16, 16, photons));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(channelMean(face, c), albedo * kSky[c], 0.005 * albedo * kSky[c]);
    }
}

// The white furnace: every surface of albedo 1 under a constant sky L has radiance L,
// however it is shaped. Inside the open box most of it is indirect light, from photons
// the sky emitted, so the environment's photons must carry the right flux. (Seeds 1-7
// give 0.9963 .. 1.0007 on llvmpipe: the tolerance is about three standard deviations.)
TEST(EnvironmentLight, WhiteFurnaceIsTheSkyEverywhere) {
    const Scene scene = openBox(1.0f);
    RenderSettings s = small(32, 32, 64, 40000);
    s.photonBounces = 64;
    const Image img = test::renderImage(scene, s);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(channelMean(img, c), kSky[c], 0.005 * kSky[c]) << "channel " << c;
    // Without photons only direct light is left: the inside is darker (a check that
    // the photons carried what they should, not that the box is lit directly).
    s.photons = 0;
    EXPECT_LT(channelMean(test::renderImage(scene, s), 0), 0.9 * kSky[0]);
}

// Photons from the sky: the flux of their first hits on a closed convex object is the
// irradiance pi L over its whole surface.
TEST(EnvironmentLight, FirstHitPhotonFluxIsPiLTimesTheArea) {
    test::gpuContext();
    const Scene scene = cubeUnderSky(0.5f, {0, 0, 3}, {0, 0, 0}, 0.8f);
    const Bvh bvh = buildBvh(scene.positions);
    const PackedScene packed = packScene(scene, bvh);
    ASSERT_EQ(packed.lights.environment, 0);
    GpuScene gpuScene(packed);
    RenderSettings settings = small(8, 8, 1, 1);
    gl::Buffer frame(sizeof(gpu::GpuFrame));
    frame.uploadValue(makeFrame(selectCamera(scene, -1, 1.0f), settings, packed, 0));
    frame.bindUniform(BINDING_FRAME);
    gpuScene.bind();
    const uint32_t photons = 400'000;
    PhotonTracer tracer(1 << 16, 1024, 4 * photons, packed.features.defines());
    PhotonTraceOptions options;
    options.photons = photons;
    options.maxBounces = 4;
    options.storeDirect = true;
    const PhotonTraceResult r = tracer.trace(options);
    EXPECT_EQ(r.globalDropped, 0u);
    glm::dvec3 direct(0.0);
    uint32_t count = 0;
    for (const gpu::GpuPhoton& p : tracer.globalPhotons().download<gpu::GpuPhoton>(r.global)) {
        if ((glm::floatBitsToUint(p.direction.w) & PHOTON_FLAG_DIRECT) == 0) continue;
        direct += glm::dvec3(p.power);
        ++count;
    }
    // The cube's shadow on the disc of the bounding radius sqrt(3)/2: a fraction of the
    // photons hits it, each carrying the same flux: binomial noise of about 0.2 %.
    ASSERT_GT(count, 100000u);
    const double area = 6.0;
    for (int c = 0; c < 3; ++c) {
        const double expected = 3.14159265358979 * kSky[c] * area;
        EXPECT_NEAR(direct[c], expected, 0.01 * expected) << "channel " << c;
    }
}

}  // namespace pf
