// The eye-path renderer against analytic answers, and its invariants: determinism,
// scale invariance, no non-finite pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numeric>

#include "common/error.h"
#include "render/renderer.h"
#include "scene/gltf_loader.h"
#include "service/checkpoint_codec.h"
#include "support/gpu_context.h"
#include "support/scene_builder.h"
#include "support/test_paths.h"

namespace pf {
namespace {

constexpr float kPi = 3.14159265358979f;

Image render(const Scene& scene, int w, int h, int passes, uint32_t seed = 1, int maxDepth = 8) {
    test::gpuContext();
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.passes = passes;
    s.seed = seed;
    s.maxDepth = maxDepth;
    s.photons = 0;  // eye paths alone: direct light and specular chains (photon_render_test)
    Renderer r(scene, s);
    for (int i = 0; i < passes; ++i) r.renderPass();
    EXPECT_EQ(r.stats().nonFiniteSamples, 0u);
    return r.image();
}

struct Stats {
    double mean = 0, stdError = 0;
};

// Mean and standard error of channel c over all pixels.
Stats channelStats(const Image& img, int c) {
    const size_t n = size_t(img.width) * img.height;
    double sum = 0, sum2 = 0;
    for (size_t i = 0; i < n; ++i) {
        double v = img.rgb[3 * i + c];
        sum += v;
        sum2 += v * v;
    }
    Stats s;
    s.mean = sum / n;
    s.stdError = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean) / n);
    return s;
}

size_t nonFinitePixels(const Image& img) {
    size_t bad = 0;
    for (float v : img.rgb) bad += !std::isfinite(v);
    return bad;
}

using test::diffuse;

Material emitter(float radiance) {
    Material m;
    m.baseColor = glm::vec3(0);
    m.emission = glm::vec3(radiance);
    return m;
}

}  // namespace

// A camera looking at an emitter sees its radiance, exactly.
TEST(Renderer, EmitterSeenDirectlyHasItsRadiance) {
    test::SceneBuilder b;
    uint32_t e = b.material(emitter(2.5f));
    b.quad({-10, -10, -1}, {10, -10, -1}, {10, 10, -1}, {-10, 10, -1}, e);
    b.camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 0.5f);
    Image img = render(b.build(), 8, 8, 1);
    for (float v : img.rgb) EXPECT_FLOAT_EQ(v, 2.5f);
}

// Point light of intensity I at height d over a Lambertian plane of albedo rho:
// L = rho I / (pi d^2) below it. A narrow camera sees only the spot under the light.
TEST(Renderer, PointLightOverPlaneMatchesAnalyticRadiance) {
    const float I = 3.0f, d = 1.5f, rho = 0.8f;
    test::SceneBuilder b;
    uint32_t white = b.material(diffuse(rho));
    b.quad({-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}, white);
    PunctualLight l;
    l.position = {0, 0, d};
    l.intensity = glm::vec3(I);
    b.light(l);
    b.camera({0, 0, 2 * d}, {0, 0, 0}, {0, 1, 0}, 0.002f);
    Image img = render(b.build(), 9, 9, 2);
    const double expected = rho * I / (kPi * d * d);
    EXPECT_NEAR(channelStats(img, 0).mean, expected, 0.01 * expected);
}

// Same for the glTF scene the generator writes (units: candela / 683).
TEST(Renderer, PointOverPlaneSceneMatchesItsExtras) {
    Scene scene = loadScene(test::scenePath("point_over_plane.gltf"));
    std::ifstream in(test::scenePath("point_over_plane.gltf"));
    auto gltf = nlohmann::json::parse(in);
    const auto& extras = gltf["scenes"][0]["extras"];
    const double candela = extras["intensityCandela"], d = extras["height"], rho = extras["albedo"];
    const double expected = rho * (candela / 683.0) / (kPi * d * d);
    Camera& c = scene.cameras.at(0);
    c.yfov = 0.002f;  // just the spot under the light
    Image img = render(scene, 9, 9, 2);
    EXPECT_NEAR(channelStats(img, 0).mean, expected, 0.01 * expected);
}

// A square emitter of half-side a at height h over a diffuse point: the reflected
// radiance is rho L F, with F the view factor of the square,
// F = (4/pi) X/sqrt(1+X^2) atan(X/sqrt(1+X^2)), X = a/h. Tests area-light sampling.
// A square emitter of radiance 1 (half-side 1) one unit above a diffuse floor of albedo
// 0.5, and a camera looking straight down at the point under its centre with a tiny
// field of view: every pixel sees the radiance the view factor gives, `expected`.
struct SquareEmitterOverPoint {
    Scene scene;
    double expected = 0;
};

SquareEmitterOverPoint squareEmitterOverPoint() {
    const float L = 1.0f, rho = 0.5f, a = 1.0f, h = 1.0f;
    test::SceneBuilder b;
    uint32_t white = b.material(diffuse(rho));
    uint32_t light = b.material(emitter(L));
    b.quad({-20, -20, 0}, {20, -20, 0}, {20, 20, 0}, {-20, 20, 0}, white);
    // Facing down (-z): counter-clockwise seen from below.
    b.quad({-a, -a, h}, {-a, a, h}, {a, a, h}, {a, -a, h}, light);
    b.camera({0, 0, 0.5f * h}, {0, 0, 0}, {0, 1, 0}, 0.002f);
    const double X = a / h, s = X / std::sqrt(1 + X * X);
    return {b.build(), rho * L * (4 / kPi) * s * std::atan(s)};
}

TEST(Renderer, SquareEmitterAboveDiffusePointMatchesViewFactor) {
    const SquareEmitterOverPoint c = squareEmitterOverPoint();
    const double expected = c.expected;
    Image img = render(c.scene, 16, 16, 32);
    Stats st = channelStats(img, 0);
    // Pixels are independent estimates: 4 standard errors, plus 0.5% for the tiny
    // spread of the view factor over the visible spot.
    EXPECT_NEAR(st.mean, expected, 4 * st.stdError + 0.005 * expected) << "stderr " << st.stdError;
}

// A pixel's light samples over passes are stratified (lib/pixel_sequence.glsl): under
// the square emitter above, each pixel's error after 16 passes is far below the 1/16 of
// its one-pass error that independent samples give (the squared error of a stratified
// two-dimensional integral of a smooth integrand falls faster than 1/passes).
TEST(Renderer, APixelsLightSamplesOverPassesAreStratified) {
    const SquareEmitterOverPoint c = squareEmitterOverPoint();
    const Scene& scene = c.scene;
    const double expected = c.expected;
    auto squaredError = [&](const Image& img) {
        double e = 0;
        const size_t n = size_t(img.width) * img.height;
        for (size_t i = 0; i < n; ++i) e += (img.rgb[3 * i] - expected) * (img.rgb[3 * i] - expected);
        return e / n;
    };
    const double one = squaredError(render(scene, 16, 16, 1)), sixteen = squaredError(render(scene, 16, 16, 16));
    EXPECT_LT(sixteen, one / 32) << "one pass " << one << ", sixteen " << sixteen;
}

TEST(Renderer, SameSeedSameImageOtherSeedOtherImage) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    Image a = render(scene, 24, 18, 2, 7);
    Image b = render(scene, 24, 18, 2, 7);
    Image c = render(scene, 24, 18, 2, 8);
    EXPECT_EQ(a.rgb, b.rgb);
    EXPECT_NE(a.rgb, c.rgb);
}

// Scaling the whole scene (camera too) by 1e-3 or 1e4 leaves an area-lit image the
// same: radiance does not depend on scale, and ray offsets follow the scene's size.
TEST(Renderer, ScaledScenesGiveTheSameImage) {
    Scene base = loadScene(test::scenePath("cornell_box.gltf"));
    Image reference = render(base, 32, 24, 4);
    const double refMean = channelStats(reference, 0).mean;
    ASSERT_GT(refMean, 0.0);
    for (float scale : {1e-3f, 1e4f}) {
        SCOPED_TRACE(scale);
        Scene s = base;
        for (auto& p : s.positions) p *= scale;
        s.bounds.min *= scale;
        s.bounds.max *= scale;
        for (auto& c : s.cameras) c.worldFromCamera[3] = glm::vec4(glm::vec3(c.worldFromCamera[3]) * scale, 1);
        Image img = render(s, 32, 24, 4);
        EXPECT_EQ(nonFinitePixels(img), 0u);
        double diff = 0;
        for (size_t i = 0; i < img.rgb.size(); ++i) diff += std::abs(img.rgb[i] - reference.rgb[i]);
        diff /= img.rgb.size();
        // Same seed, same paths: only rays that graze an edge may differ.
        EXPECT_LT(diff, 0.01 * refMean) << "mean abs difference " << diff;
    }
}

TEST(Renderer, EverySceneRendersWithoutNonFinitePixels) {
    for (const auto& entry : std::filesystem::directory_iterator(test::sourceDir() / "scenes")) {
        const auto ext = entry.path().extension();
        if (ext != ".gltf" && ext != ".glb") continue;
        SCOPED_TRACE(entry.path().string());
        Scene scene = loadScene(entry.path());
        Image img = render(scene, 20, 15, 2);
        EXPECT_EQ(nonFinitePixels(img), 0u);
        test::gpuContext();
        RenderSettings s;
        s.width = 20;
        s.height = 15;
        s.photons = 5000;
        s.finalGather = 2;
        Renderer withPhotons(scene, s);
        withPhotons.renderPass();
        EXPECT_EQ(withPhotons.stats().nonFiniteSamples, 0u);
        EXPECT_EQ(nonFinitePixels(withPhotons.image()), 0u);
        for (float v : img.rgb) ASSERT_GE(v, 0.0f);
    }
}

}  // namespace pf

namespace pf {

// Renders `passes` passes straight through, and again stopped after `stopAt` and
// resumed in a fresh Renderer from its checkpoint.
struct ResumeRun {
    Image straight, resumed;
    Checkpoint checkpoint;
    int resumedPasses = 0;
};

ResumeRun renderStraightAndResumed(const Scene& scene, const RenderSettings& s, int stopAt, int passes) {
    test::gpuContext();
    ResumeRun run;
    Renderer straight(scene, s);
    for (int i = 0; i < passes; ++i) straight.renderPass();
    run.straight = straight.image();
    Renderer first(scene, s);
    for (int i = 0; i < stopAt; ++i) first.renderPass();
    run.checkpoint = first.checkpoint();
    Renderer resumed(scene, s);
    resumed.restore(run.checkpoint);
    for (int i = stopAt; i < passes; ++i) resumed.renderPass();
    run.resumed = resumed.image();
    run.resumedPasses = resumed.passes();
    Checkpoint wrong = run.checkpoint;
    wrong.width += 1;
    EXPECT_THROW(resumed.restore(wrong), SettingsError);
    return run;
}

RenderSettings checkpointSettings(int photons) {
    RenderSettings s;
    s.width = 24;
    s.height = 18;
    s.photons = photons;
    return s;
}

// A render stopped at pass 3 and resumed from its checkpoint gives the image an
// uninterrupted render gives: the passes after it use the same random numbers.
TEST(Renderer, CheckpointResumesExactly) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    ResumeRun run = renderStraightAndResumed(scene, checkpointSettings(0), 3, 6);
    EXPECT_EQ(run.checkpoint.passes, 3);
    EXPECT_EQ(run.resumedPasses, 6);
    EXPECT_EQ(run.resumed.rgb, run.straight.rgb);
}

// With photons the resumed render continues the radius schedule of the interrupted
// one; photon stores are appended in atomic order, so images agree to rounding.
TEST(Renderer, CheckpointResumesPhotonRendersToRounding) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    ResumeRun run = renderStraightAndResumed(scene, checkpointSettings(10000), 2, 4);
    EXPECT_GT(run.checkpoint.photonRadius, 0.0f);
    double diff = 0, total = 0;
    for (size_t i = 0; i < run.resumed.rgb.size(); ++i) {
        diff += std::abs(run.resumed.rgb[i] - run.straight.rgb[i]);
        total += run.straight.rgb[i];
    }
    EXPECT_LT(diff / total, 1e-4);
}

// Where photon work dominates (a small image, many photons) each map serves several
// eye samples (render/eye_sample_schedule.h). A render stopped inside a map rebuilds
// that map with its own seed and serves the rest of its samples, as the uninterrupted
// render does; the checkpoint carries the measure the schedule was made from.
TEST(Renderer, CheckpointResumesInsideAPhotonMapToRounding) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    RenderSettings s = checkpointSettings(10000);
    s.estimator = Estimator::kProgressive;
    s.passes = 8;
    test::gpuContext();
    Renderer probe(scene, s);
    for (int i = 0; i < 3; ++i) probe.renderPass();
    const RenderStats stats = probe.stats();
    ASSERT_GE(stats.eyeSamplesPerMap, 3u) << "the test needs a map of several samples";
    ASSERT_EQ(stats.photonPasses, 2u) << "pass 0 measures, passes 1.. share map 1";
    EXPECT_GT(stats.photonWorkPerPhoton, 0.0);

    ResumeRun run = renderStraightAndResumed(scene, s, 2, 6);  // pass 2 lies inside map 1
    EXPECT_FLOAT_EQ(run.checkpoint.photonWorkPerPhoton, float(stats.photonWorkPerPhoton));
    double diff = 0, total = 0;
    for (size_t i = 0; i < run.resumed.rgb.size(); ++i) {
        diff += std::abs(run.resumed.rgb[i] - run.straight.rgb[i]);
        total += run.straight.rgb[i];
    }
    EXPECT_LT(diff / total, 1e-4);
}

// A job resumed on another worker gets its checkpoint through the wire format: with
// SPPM (the default) the per-pixel radii and flux travel with the sums (version 3), so
// the resumed render agrees with the uninterrupted one to rounding. Without them
// (a version-2 checkpoint) every pixel reseeds its radius; the image stays
// consistent but is measurably another one, which is what shows the stats were used.
TEST(Renderer, CheckpointResumesSppmThroughTheWire) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    test::gpuContext();
    RenderSettings s = checkpointSettings(10000);
    s.estimator = Estimator::kSppm;  // both maps: the Cornell box has no caustic map
    s.passes = 4;
    Renderer straight(scene, s);
    for (int i = 0; i < 4; ++i) straight.renderPass();
    const Image reference = straight.image();

    Renderer first(scene, s);
    for (int i = 0; i < 2; ++i) first.renderPass();
    const Checkpoint local = first.checkpoint();
    ASSERT_FALSE(local.sppmPixels.empty());
    const std::string bytes = service::encodeCheckpoint(local);
    api::CheckpointHeader header;
    ASSERT_EQ(api::checkCheckpoint(bytes, s.width, s.height, s.passes, &header), "");
    EXPECT_EQ(header.version, api::kCheckpointVersion);
    EXPECT_EQ(header.sppmLayers, 1u) << "no final gather: the eye hit's layer only";
    const Checkpoint wire = service::decodeCheckpoint(bytes);
    EXPECT_EQ(wire.sppmPixels, local.sppmPixels);

    auto resumeFrom = [&](const Checkpoint& c) {
        Renderer resumed(scene, s);
        resumed.restore(c);
        for (int i = 2; i < 4; ++i) resumed.renderPass();
        const Image img = resumed.image();
        double diff = 0, total = 0;
        for (size_t i = 0; i < img.rgb.size(); ++i) {
            diff += std::abs(img.rgb[i] - reference.rgb[i]);
            total += reference.rgb[i];
        }
        return diff / total;
    };
    const double withStats = resumeFrom(wire);
    Checkpoint reseeded = wire;
    reseeded.sppmPixels.clear();
    const double withoutStats = resumeFrom(reseeded);
    EXPECT_LT(withStats, 1e-4);
    EXPECT_GT(withoutStats, 10 * std::max(withStats, 1e-6)) << "the statistics change the resumed passes";
}

// The eye wavefront runs as many bounce rounds as the scene can use (RenderPlan::
// eyeDepth): one in a diffuse room, maxDepth where a mirror or glass continues paths.
// Counted as intersect launches per pass; that the diffuse images stay right is what
// the reference tests of the diffuse scenes check.
TEST(Renderer, EyeLoopIsAsDeepAsTheScene) {
    test::gpuContext();
    auto intersectLaunches = [](const Scene& scene, RenderSettings s) {
        Renderer r(scene, s);
        r.renderPass();
        const RenderStats st = r.stats();
        const auto it = st.stages.find("render: intersect");
        return it == st.stages.end() ? uint64_t(0) : it->second.launches;
    };
    RenderSettings s = checkpointSettings(2000);
    s.maxDepth = 6;
    const Scene diffuse = loadScene(test::scenePath("cornell_box.gltf"));
    const Scene glass = loadScene(test::scenePath("glass_mirror_box.gltf"));
    EXPECT_EQ(intersectLaunches(diffuse, s), 1u);
    EXPECT_EQ(intersectLaunches(glass, s), 6u);
    s.finalGather = 2;
    EXPECT_EQ(intersectLaunches(diffuse, s), 2u);
}

// The even/odd estimate tracks the true relMSE of a noisy render (direct light only,
// where there is no bias) within a factor of two.
TEST(Renderer, ErrorEstimateTracksTheTrueError) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    test::gpuContext();
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.photons = 0;
    RenderSettings refSettings = s;
    refSettings.seed = 1234;
    Renderer ref(scene, refSettings);
    for (int i = 0; i < 512; ++i) ref.renderPass();
    const Image reference = ref.image();
    Renderer r(scene, s);
    for (int i = 0; i < 16; ++i) r.renderPass();
    const Image img = r.image();
    double truth = 0;
    for (size_t i = 0; i < img.rgb.size(); ++i) {
        const double d = img.rgb[i] - reference.rgb[i];
        truth += d * d / (double(reference.rgb[i]) * reference.rgb[i] + 0.01);
    }
    truth /= img.rgb.size();
    const double estimate = r.errorEstimate();
    EXPECT_GT(estimate, 0.5 * truth);
    EXPECT_LT(estimate, 2.0 * truth);
}

}  // namespace pf
