// Photon mapping end to end on the analytic and caustic scenes: energy of the stored
// photons, the furnace's radiance e / (1 - a), the glass sphere's caustic where a light
// tracer puts it, colour bleeding, and error that keeps falling in progressive mode.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "bvh/bvh_builder.h"
#include "gl/dispatch.h"
#include "photons/photon_tracer.h"
#include "render/frame_constants.h"
#include "render/gpu_scene.h"
#include "render/photon_budget.h"
#include "render/render_plan.h"
#include "render/renderer.h"
#include "scene/camera_selection.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/render_image.h"
#include "support/test_paths.h"

namespace pf {
namespace {

RenderSettings small(int w, int h, int passes, int photons) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.passes = passes;
    s.photons = photons;
    return s;
}

double mean(const Image& img, int c) {
    double sum = 0;
    for (size_t i = 0; i < img.rgb.size() / 3; ++i) sum += img.rgb[3 * i + c];
    return sum / (img.rgb.size() / 3);
}

nlohmann::json extras(const std::string& scene) {
    std::ifstream in(test::scenePath(scene));
    return nlohmann::json::parse(in)["scenes"][0]["extras"];
}

}  // namespace

// A closed diffuse sphere of albedo a emitting e inward: every photon is stored at each
// diffuse hit, so the stored flux is pi A e (1 + a + a^2 + ...) = pi A e / (1 - a).
// (The sphere is double-sided; photons leaving its outer face find nothing to hit.)
TEST(PhotonTracer, FurnaceStoresTheAnalyticFlux) {
    test::gpuContext();
    Scene scene = loadScene(test::scenePath("furnace.gltf"));
    const auto x = extras("furnace.gltf");
    const double a = x["albedo"], e = x["emission"];
    Bvh bvh = buildBvh(scene.positions);
    PackedScene packed = packScene(scene, bvh);
    GpuScene gpuScene(packed);
    RenderSettings settings = small(8, 8, 1, 200000);
    gl::Buffer frame = gl::Buffer(sizeof(gpu::GpuFrame));
    frame.uploadValue(makeFrame(selectCamera(scene, -1, 1.0f), settings, packed, 0));
    frame.bindUniform(BINDING_FRAME);
    gpuScene.bind();

    PhotonTracer tracer(1 << 16, 1024, 2'000'000, packed.features.defines());
    PhotonTraceOptions options;
    options.photons = 200000;
    options.maxBounces = 64;
    options.storeDirect = true;
    PhotonTraceResult r = tracer.trace(options);
    EXPECT_EQ(r.globalDropped, 0u);
    EXPECT_EQ(r.caustic, 0u);
    auto photons = tracer.globalPhotons().download<gpu::GpuPhoton>(r.global);
    double stored = 0;
    for (const auto& p : photons) stored += p.power.x;
    const double expected = 3.14159265358979 * packed.surfaceArea * e / (1 - a);
    EXPECT_NEAR(stored, expected, 0.01 * expected) << r.global << " photons";
}

// Caustic photons aimed at the mirrors and glass carry the same caustic flux as the
// few regular photons that happen to find them: aiming changes the noise, not the mean.
TEST(PhotonTracer, TargetedCausticPhotonsCarryTheSameFlux) {
    test::gpuContext();
    Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    Bvh bvh = buildBvh(scene.positions);
    PackedScene packed = packScene(scene, bvh);
    ASSERT_FALSE(packed.specularBounds.empty());
    GpuScene gpuScene(packed);
    RenderSettings settings = small(8, 8, 1, 1);
    gl::Buffer frame = gl::Buffer(sizeof(gpu::GpuFrame));
    frame.uploadValue(makeFrame(selectCamera(scene, -1, 1.0f), settings, packed, 0));
    frame.bindUniform(BINDING_FRAME);
    gpuScene.bind();
    PhotonTracer tracer(1 << 18, 400000, 400000, packed.features.defines());
    auto causticFlux = [&](const PhotonTraceOptions& o, uint32_t* count) {
        PhotonTraceResult r = tracer.trace(o);
        EXPECT_EQ(r.causticDropped, 0u);
        *count = r.caustic;
        double sum = 0;
        for (const auto& p : tracer.causticPhotons().download<gpu::GpuPhoton>(r.caustic)) sum += p.power.y;
        return sum;
    };
    PhotonTraceOptions regular;
    regular.photons = 1'000'000;
    PhotonTraceOptions aimed;
    aimed.photons = 1000;
    aimed.causticPhotons = 100'000;
    const glm::vec3 c = packed.specularBounds.center();
    aimed.target = glm::vec4(c, 0.5f * glm::length(packed.specularBounds.extent()));
    uint32_t regularCount = 0, aimedCount = 0;
    const double regularFlux = causticFlux(regular, &regularCount);
    const double aimedFlux = causticFlux(aimed, &aimedCount);
    ASSERT_GT(regularCount, 2000u);
    EXPECT_GT(aimedCount, regularCount / 10);  // ten times fewer photons emitted for them
    EXPECT_NEAR(aimedFlux, regularFlux, 0.08 * regularFlux)
        << regularCount << " regular vs " << aimedCount << " aimed caustic photons";
}

// The default estimator follows the lights: the point-lit caustic ring's caustic map
// by SPPM, the area-lit glass-and-mirror box's by PPPM (SceneFeatures::pointLit).
TEST(PhotonRender, AutoEstimatorFollowsTheLights) {
    for (const auto& [file, pointLit] : {std::pair{"caustic_ring.gltf", true}, {"glass_mirror_box.gltf", false}}) {
        SCOPED_TRACE(file);
        Scene scene = loadScene(test::scenePath(file));
        const PackedScene packed = packScene(scene, buildBvh(scene.positions));
        EXPECT_EQ(packed.features.pointLit, pointLit);
        const RenderPlan plan = planRender(packed.features, RenderSettings{});
        EXPECT_EQ(plan.causticEstimator, pointLit ? Estimator::kSppm : Estimator::kProgressive);
        EXPECT_EQ(plan.globalEstimator, Estimator::kProgressive);
    }
}

// Inside the furnace every pixel sees e / (1 - a): emission, direct light by shadow
// rays, and all further bounces from the global photon map.
TEST(PhotonRender, FurnaceRadianceIsAnalytic) {
    Scene scene = loadScene(test::scenePath("furnace.gltf"));
    const double expected = extras("furnace.gltf")["expectedRadiance"];
    for (const char* estimator : {"radius", "knn", "progressive", "sppm", "auto"}) {
        SCOPED_TRACE(estimator);
        RenderSettings s = small(16, 16, 8, 40000);
        s.estimator = settingNamed<Estimator>(estimator);
        s.photonBounces = 64;
        Image img = test::renderImage(scene, s);
        EXPECT_NEAR(mean(img, 0), expected, 0.01 * expected);
    }
    // With a final gather the eye hit reads the map one bounce later: same answer.
    RenderSettings gather = small(8, 8, 4, 40000);
    gather.photonBounces = 64;
    gather.finalGather = 8;
    EXPECT_NEAR(mean(test::renderImage(scene, gather), 0), expected, 0.01 * expected);
}

// photons = "auto" (the default) grows the count pass by pass and shrinks the radius
// with it (render/photon_budget.h): the furnace's answer stays analytic, every pass
// emits what the budget says, and the last pass's radius is the schedule's times
// sqrt(N_0 / N_last).
TEST(PhotonRender, AutoPhotonsGrowAndKeepTheFurnaceAnalytic) {
    Scene scene = loadScene(test::scenePath("furnace.gltf"));
    const double expected = extras("furnace.gltf")["expectedRadiance"];
    test::gpuContext();
    RenderSettings s = small(128, 128, 16, RenderSettings::kAutoPhotons);
    s.estimator = Estimator::kProgressive;
    s.photonBounces = 64;
    const PhotonBudget budget(s, false);
    ASSERT_GT(budget.forPass(15).photons, budget.forPass(0).photons);  // 128x128 grows: 4096 to 16384
    Renderer r(scene, s);
    uint64_t emitted = 0;
    for (int pass = 0; pass < s.passes; ++pass) {
        r.renderPass();
        emitted += budget.forPass(uint32_t(pass)).photons;
        EXPECT_EQ(r.stats().lastPhotonPass.counts.photons, budget.forPass(uint32_t(pass)).photons) << pass;
    }
    const RenderStats stats = r.stats();
    EXPECT_EQ(stats.photonsEmitted, emitted);
    EXPECT_EQ(stats.photonsDropped, 0u);
    EXPECT_EQ(stats.lastPhotonPass.trace.retraces, 0u);  // buffers were reserved ahead
    EXPECT_NEAR(mean(r.image(), 0), expected, 0.01 * expected);
    double r2 = double(r.checkpoint().photonRadius) * r.checkpoint().photonRadius;
    r2 *= double(budget.forPass(0).photons) / budget.forPass(15).photons;
    for (int i = 1; i <= 15; ++i) r2 *= (i + s.alpha) / (i + 1.0);
    EXPECT_NEAR(stats.lastPhotonPass.globalRadius, std::sqrt(r2), 1e-5 * std::sqrt(r2));
}

// A small image with many photons: tracing a map costs far more than an eye sample, so
// each map serves several (render/eye_sample_schedule.h); the furnace stays analytic,
// and every photon pass emits its full count once, however many samples read it.
TEST(PhotonRender, PhotonHeavyMapsServeSeveralEyeSamplesAndStayAnalytic) {
    Scene scene = loadScene(test::scenePath("furnace.gltf"));
    const double expected = extras("furnace.gltf")["expectedRadiance"];
    test::gpuContext();
    RenderSettings s = small(16, 16, 12, 40000);
    s.estimator = Estimator::kProgressive;
    s.photonBounces = 64;
    Renderer r(scene, s);
    for (int pass = 0; pass < s.passes; ++pass) r.renderPass();
    const RenderStats stats = r.stats();
    EXPECT_GT(stats.eyeSamplesPerMap, 1u);
    EXPECT_LT(stats.photonPasses, uint32_t(s.passes));
    EXPECT_EQ(stats.photonsEmitted, uint64_t(stats.photonPasses) * 40000u);
    EXPECT_NEAR(mean(r.image(), 0), expected, 0.01 * expected);
    EXPECT_TRUE(std::isfinite(r.errorEstimate()));

    // A count set by hand holds from the first map on; "auto" above chose its own.
    RenderSettings three = s;
    three.eyeSamplesPerMap = 3;
    three.passes = 7;
    Renderer fixed(scene, three);
    for (int pass = 0; pass < three.passes; ++pass) fixed.renderPass();
    EXPECT_EQ(fixed.stats().photonPasses, 3u);  // passes 0-2, 3-5, 6
    EXPECT_EQ(fixed.stats().photonsEmitted, 3u * 40000u);
    EXPECT_NEAR(mean(fixed.image(), 0), expected, 0.01 * expected);

    // SPPM counts each map once per pixel: one sample a map, whatever the work or the
    // setting.
    s.estimator = Estimator::kSppm;
    s.eyeSamplesPerMap = 4;
    Renderer sppm(scene, s);
    for (int pass = 0; pass < 4; ++pass) sppm.renderPass();
    EXPECT_EQ(sppm.stats().photonPasses, 4u);
    EXPECT_EQ(sppm.stats().eyeSamplesPerMap, 1u);
}

// "auto" aims caustic photons only at caustics someone sees (render/photon_budget.h):
// from the scene's camera every pass aims the full count; from a camera over a corner
// of the floor that no caustic reaches, the passes after the first aim a sixteenth.
TEST(PhotonRender, AutoAimsOnlyAProbeAtCausticsNobodySees) {
    Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    test::gpuContext();
    RenderSettings s = small(48, 36, 4, RenderSettings::kAutoPhotons);
    const PhotonBudget budget(s, true);
    auto aimed = [&](const RenderSettings& settings, uint64_t* lit) {
        Renderer r(scene, settings);
        std::vector<uint32_t> counts;
        for (int pass = 0; pass < settings.passes; ++pass) {
            r.renderPass();
            counts.push_back(r.stats().lastPhotonPass.counts.causticPhotons);
        }
        *lit = r.stats().causticEstimatesLit;
        return counts;
    };
    uint64_t lit = 0;
    const std::vector<uint32_t> seen = aimed(s, &lit);
    EXPECT_GT(lit, 0u);
    for (int pass = 0; pass < s.passes; ++pass) EXPECT_EQ(seen[pass], budget.forPass(pass).causticPhotons) << pass;

    // Looking straight down at the floor's (+x, -z) corner, far from the sphere's
    // caustic (-x) and the ring's (inside it); camera-to-world, column-major.
    RenderSettings corner = s;
    corner.cameraTransform = std::array<double, 16>{1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 1.6, 0.6, -1.6, 1};
    const std::vector<uint32_t> unseen = aimed(corner, &lit);
    EXPECT_EQ(lit, 0u);
    EXPECT_EQ(unseen[0], budget.forPass(0).causticPhotons);
    for (int pass = 1; pass < s.passes; ++pass) {
        EXPECT_EQ(unseen[pass], budget.forPass(pass, false).causticPhotons) << pass;
        EXPECT_EQ(unseen[pass] * 16, budget.forPass(pass).causticPhotons) << pass;
    }
}

// The glass sphere of caustic_ring focuses the point light behind it: a light
// tracer's answer is the line from the light through the sphere's centre meeting the
// floor. The caustic map's contribution there is far above its contribution at the
// mirror point on the lit side of the sphere, where no caustic can be.
TEST(PhotonRender, GlassSphereCausticLiesOnTheLightAxis) {
    Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    const int W = 64, H = 48;
    RenderSettings on = small(W, H, 3, 150000);
    // The baseline without caustics is direct light alone: `causticMap = off` moves
    // the caustic photons into the global map, it does not drop them.
    RenderSettings off = on;
    off.photons = 0;
    RenderStats stats;
    Image withCaustics = test::renderImage(scene, on, &stats);
    EXPECT_GT(stats.lastPhotonPass.trace.caustic, 300u);
    Image without = test::renderImage(scene, off);

    const glm::vec3 light(0.0f, 1.2f, 3.0f), centre(-1.1f, 0.301f, 0.3f);
    const glm::vec3 d = centre - light;
    const glm::vec3 focus = light + d * (light.y / -d.y);  // on the floor y = 0
    const glm::vec3 contact(centre.x, 0.0f, centre.z);
    const glm::vec3 litSide = 2.0f * contact - focus;
    const Camera cam = selectCamera(scene, -1, float(W) / H);
    auto pixelOf = [&](glm::vec3 p) {
        // p is in the file's coordinates; the camera in the render frame (Scene::origin).
        const glm::vec4 pc =
            glm::inverse(cam.worldFromCamera) * glm::vec4(glm::vec3(glm::dvec3(p) - scene.origin), 1.0f);
        const float t = std::tan(0.5f * cam.yfov);
        const float nx = pc.x / (-pc.z * t * (float(W) / H)), ny = pc.y / (-pc.z * t);
        return glm::ivec2(int((nx + 1) / 2 * W), int((1 - ny) / 2 * H));
    };
    auto windowDiff = [&](glm::ivec2 c) {
        double sum = 0;
        int n = 0;
        for (int y = c.y - 2; y <= c.y + 2; ++y)
            for (int x = c.x - 2; x <= c.x + 2; ++x) {
                if (x < 0 || y < 0 || x >= W || y >= H) continue;
                sum += withCaustics.at(x, y, 1) - without.at(x, y, 1);
                ++n;
            }
        return n ? sum / n : 0.0;
    };
    const glm::ivec2 pf = pixelOf(focus), pl = pixelOf(litSide);
    ASSERT_TRUE(pf.x >= 0 && pf.x < W && pf.y >= 0 && pf.y < H) << pf.x << "," << pf.y;
    ASSERT_TRUE(pl.x >= 0 && pl.x < W && pl.y >= 0 && pl.y < H) << pl.x << "," << pl.y;
    const double atFocus = windowDiff(pf), atLitSide = windowDiff(pl);
    EXPECT_GT(atFocus, 0.02);
    EXPECT_GT(atFocus, 5 * std::max(atLitSide, 0.0)) << "focus " << pf.x << "," << pf.y << " lit side "
                                                    << pl.x << "," << pl.y;
}

// The three builders make the same maps from the same photons (stencil up to the
// photons it drops and compensates), so the images agree.
TEST(PhotonRender, BuildersAgreeInTheImage) {
    Scene scene = loadScene(test::scenePath("glass_mirror_box.gltf"));
    RenderSettings s = small(24, 24, 2, 30000);
    s.photonMap = PhotonMapBuilderKind::kCounting;
    const Image counting = test::renderImage(scene, s);
    for (const char* builder : {"bitonic", "stencil"}) {
        SCOPED_TRACE(builder);
        s.photonMap = settingNamed<PhotonMapBuilderKind>(builder);
        RenderStats stats;
        const Image other = test::renderImage(scene, s, &stats);
        double diff = 0, total = 0;
        for (size_t i = 0; i < other.rgb.size(); ++i) {
            diff += std::abs(other.rgb[i] - counting.rgb[i]);
            total += counting.rgb[i];
        }
        // Exact builders: float summation order only. Stencil: its dropped photons'
        // power moves onto the kept ones of the same cell.
        const double allowed = s.photonMap == PhotonMapBuilderKind::kStencil ? 0.05 : 1e-4;
        EXPECT_LT(diff / total, allowed) << "stencil dropped " << stats.lastPhotonPass.stencilDropped;
    }
}

// Colour bleeding: the white floor next to the red wall is redder than next to the
// green one — only indirect light (the global map) can do that.
TEST(PhotonRender, CornellBoxShowsColourBleeding) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    Image gi = test::renderImage(scene, small(48, 36, 3, 60000));
    auto redness = [&](int x0, int x1) {
        double r = 0, g = 0;
        for (int y = 30; y < 35; ++y)
            for (int x = x0; x < x1; ++x) {
                r += gi.at(x, y, 0);
                g += gi.at(x, y, 1);
            }
        return r / std::max(g, 1e-9);
    };
    EXPECT_GT(redness(8, 14), 1.05 * redness(34, 40));
}

// Progressive photon mapping is consistent: the error against a long render keeps
// falling with passes instead of stopping at the bias of one photon map.
TEST(PhotonRender, ProgressiveErrorFallsWithPasses) {
    Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    test::gpuContext();
    RenderSettings s = small(24, 18, 64, 20000);
    RenderSettings refSettings = s;
    refSettings.seed = 99;
    refSettings.passes = 256;
    Image reference = test::renderImage(scene, refSettings);
    Renderer r(scene, s);
    auto relMse = [&](const Image& img) {
        double sum = 0;
        for (size_t i = 0; i < img.rgb.size(); ++i) {
            const double ref = reference.rgb[i], d = img.rgb[i] - ref;
            sum += d * d / (ref * ref + 0.01);
        }
        return sum / img.rgb.size();
    };
    std::vector<double> errors;
    for (int pass = 1; pass <= 64; ++pass) {
        r.renderPass();
        if (pass == 4 || pass == 16 || pass == 64) errors.push_back(relMse(r.image()));
    }
    EXPECT_LT(errors[1], errors[0]);
    EXPECT_LT(errors[2], errors[1]);
    EXPECT_LT(errors[2], 0.5 * errors[0]);
}

// `causticMap = off` sends caustic photons to the global map instead of dropping them
// (issue 11): the same photons are stored, and the glass sphere's caustic is still
// in the image, read from the global map.
TEST(PhotonRender, CausticMapOffKeepsTheCausticPhotons) {
    Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    RenderSettings on = small(32, 24, 2, 100000);
    on.causticPhotons = 0;  // caustics from the regular photons: both runs trace the same ones
    on.estimator = Estimator::kSppm;  // one estimator for both maps, so only where photons go differs
    RenderSettings off = on;
    off.causticMap = CausticMapMode::kOff;
    RenderStats withMap, withoutMap;
    const Image a = test::renderImage(scene, on, &withMap);
    const Image b = test::renderImage(scene, off, &withoutMap);
    const PhotonTraceResult& t = withMap.lastPhotonPass.trace;
    ASSERT_GT(t.caustic, 100u);
    EXPECT_EQ(withoutMap.lastPhotonPass.trace.caustic, 0u);
    EXPECT_EQ(withoutMap.lastPhotonPass.trace.global, t.global + t.caustic);
    EXPECT_EQ(withoutMap.photonsDropped, 0u);
    EXPECT_EQ(withoutMap.photonsStored, withMap.photonsStored);
    // The image keeps the caustic's light: the means agree to the estimators' noise.
    EXPECT_NEAR(mean(b, 1), mean(a, 1), 0.03 * mean(a, 1));
}

// The global buffer starts at 4x the photons a pass emits; a pass that stores more than
// it holds (a bright closed room, a final gather's direct photons) grows it and is
// traced again with the same random numbers, so nothing is dropped (issue 11). Where
// the buffer may
// not grow, the drops are counted.
TEST(PhotonTracer, FullGlobalBufferGrowsAndRetraces) {
    test::gpuContext();
    Scene scene = loadScene(test::scenePath("furnace.gltf"));
    Bvh bvh = buildBvh(scene.positions);
    PackedScene packed = packScene(scene, bvh);
    GpuScene gpuScene(packed);
    RenderSettings settings = small(8, 8, 1, 20000);
    gl::Buffer frame = gl::Buffer(sizeof(gpu::GpuFrame));
    frame.uploadValue(makeFrame(selectCamera(scene, -1, 1.0f), settings, packed, 0));
    frame.bindUniform(BINDING_FRAME);
    gpuScene.bind();
    PhotonTraceOptions options;
    options.photons = 20000;
    options.maxBounces = 64;
    options.storeDirect = true;

    PhotonTracer roomy(1 << 16, 1024, 4'000'000, packed.features.defines());
    const PhotonTraceResult expected = roomy.trace(options);
    ASSERT_EQ(expected.globalDropped, 0u);
    // Half the photons leave the double-sided sphere outward and are lost, the others
    // store about 2 each (albedo 0.5): a buffer of half the photons overflows, as 4x
    // does in a closed room of albedo 0.8.
    const uint32_t tightCapacity = options.photons / 2;
    ASSERT_GT(expected.global, tightCapacity + tightCapacity / 2);

    PhotonTracer tight(1 << 16, 1024, tightCapacity, packed.features.defines());
    const PhotonTraceResult grown = tight.trace(options);
    EXPECT_EQ(grown.globalDropped, 0u);
    EXPECT_GE(grown.retraces, 1u);
    EXPECT_EQ(grown.global, expected.global);
    EXPECT_GE(tight.globalCapacity(), expected.global);

    PhotonTracer capped(1 << 16, 1024, tightCapacity, packed.features.defines());
    capped.setMaxCapacity(tightCapacity);
    const PhotonTraceResult dropped = capped.trace(options);
    EXPECT_EQ(dropped.global, tightCapacity);
    EXPECT_EQ(dropped.global + dropped.globalDropped, expected.global);
}

// SPPM's statistics and the image agree: the photon part of each pixel (the render
// minus the same render without photons: same seed, same eye paths and light
// samples) is the paper's tau / (n pi R^2) of that pixel's global-map statistics.
TEST(PhotonRender, SppmStatisticsAreTheImagesPhotonPart) {
    test::gpuContext();
    Scene scene = loadScene(test::scenePath("furnace.gltf"));
    RenderSettings s = small(8, 8, 6, 20000);
    s.estimator = Estimator::kSppm;
    s.photonBounces = 64;
    Renderer r(scene, s);
    for (int i = 0; i < s.passes; ++i) r.renderPass();
    const Image withPhotons = r.image();
    RenderSettings direct = s;
    direct.photons = 0;
    const Image without = test::renderImage(scene, direct);
    ASSERT_NE(r.photonMaps(), nullptr);
    const PhotonMaps& maps = *r.photonMaps();
    ASSERT_FALSE(maps.hasCausticMap());
    const auto state = maps.sppmPixels().download<gpu::GpuSppmPixel>(2 * maps.sppmEntriesPerMap());
    const uint32_t global = maps.sppmEntriesPerMap();
    double photonPart = 0;
    for (int p = 0; p < s.width * s.height; ++p) {
        const gpu::GpuSppmPixel& g = state[global + p];
        ASSERT_GT(g.tau.w, 0.0f) << "pixel " << p << " never seeded";
        const double paper = g.tau.x / (s.passes * 3.14159265358979 * double(g.tau.w) * g.tau.w);
        const double image = withPhotons.rgb[3 * p] - without.rgb[3 * p];
        EXPECT_NEAR(image, paper, 1e-3 * paper + 1e-5) << "pixel " << p;
        photonPart += image;
    }
    EXPECT_GT(photonPart, 0.0);
    EXPECT_EQ(r.stats().truncatedSearches, 0u);
}

}  // namespace pf
