// Photons where the camera looks (issue 32; worker/photons/emission_guide.h): the
// guides move where punctual and directional lights send their photons, never what
// the image converges to.
#include <gtest/gtest.h>

#include <cmath>

#include "render/renderer.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/test_paths.h"

namespace pf {
namespace {

struct GuidedRender {
    double mean = 0;
    PhotonUsefulness usefulness;
    PassPhotons usefulnessOf;
    RenderStats stats;
};

GuidedRender renderWith(const Scene& scene, RenderSettings s, const std::string& guide, int passes) {
    test::gpuContext();
    s.emissionGuide = settingNamed<EmissionGuideMode>(guide);
    s.passes = passes;
    Renderer r(scene, s);
    for (int i = 0; i < passes; ++i) r.renderPass();
    GuidedRender out;
    const Image img = r.image();
    double sum = 0;
    for (float v : img.rgb) sum += v;
    out.mean = sum / double(img.rgb.size());
    out.stats = r.stats();
    out.usefulness = out.stats.lastPhotonPass.usefulness;
    out.usefulnessOf = out.stats.lastPhotonPass.usefulnessOf;
    return out;
}

double usefulPerEmitted(const GuidedRender& g) {
    return double(g.usefulness.globalUseful) / std::max(1u, g.usefulnessOf.photons);
}

RenderSettings small() {
    RenderSettings s;
    s.width = 48;
    s.height = 48;
    return s;
}

// The sun through the window of a closed room: emitted over the scene's bounding disc,
// about one photon in a hundred reaches a surface the camera sees; the guide learns the
// window (its photons carry their density), so most of them do, and the image's mean
// (sunlit floor, indirect light, the sphere's caustic) stays where it was.
TEST(EmissionGuide, SunThroughAWindowStoresWhereTheCameraLooksWithTheSameMean) {
    const Scene scene = loadScene(test::scenePath("sun_room.gltf"));
    const GuidedRender uniform = renderWith(scene, small(), "off", 24);
    const GuidedRender guided = renderWith(scene, small(), "auto", 24);
    ASSERT_TRUE(uniform.usefulness.measured);
    ASSERT_TRUE(guided.usefulness.measured);
    EXPECT_LT(usefulPerEmitted(uniform), 0.03) << "uniform emission wastes most photons on the outside";
    // At 48x48 the eye's queries mark fewer voxels than at 256x256 (0.39 there).
    EXPECT_GT(usefulPerEmitted(guided), 0.08) << "the guide sends photons through the window";
    EXPECT_GT(usefulPerEmitted(guided), 10 * usefulPerEmitted(uniform));
    // Aimed caustic photons: through the glass sphere onto floor the camera sees.
    EXPECT_GT(double(guided.usefulness.causticUseful) / guided.usefulnessOf.causticPhotons,
              double(uniform.usefulness.causticUseful) / uniform.usefulnessOf.causticPhotons);
    // At this size each mean spreads by about 1.5 % over seeds (seeds 1-4: guided over
    // uniform 1.031, 1.003, 0.981, 0.984; `photonfarm render scenes/sun_room.gltf --width 48
    // --height 48 --passes 24 --seed N`, with and without --emission-guide off, image means),
    // so 4 % is the noise's, not a bias's, margin.
    EXPECT_NEAR(guided.mean / uniform.mean, 1.0, 0.04);
    EXPECT_EQ(guided.stats.nonFiniteSamples, 0u);
}

// A point light over a floor with a glass sphere and a mirror ring, guided by
// emissionGuide = all: regular and aimed photons are guided; the mean stays.
TEST(EmissionGuide, PointLitCausticsKeepTheirMean) {
    const Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    const GuidedRender uniform = renderWith(scene, small(), "off", 16);
    const GuidedRender guided = renderWith(scene, small(), "all", 16);
    EXPECT_NEAR(guided.mean / uniform.mean, 1.0, 0.02);
    EXPECT_GE(double(guided.usefulness.causticUseful) / guided.usefulnessOf.causticPhotons,
              double(uniform.usefulness.causticUseful) / uniform.usefulnessOf.causticPhotons);
}

// One seed, one image: the guides learn from integer counts summed in a fixed order.
// Photon stores land in atomic order, so the maps' sums agree to rounding, and a gather
// that reads a crowded cell at a stride (lib/knn.glsl) reads other photons of it: two
// renders differ by up to a few 1e-4 of the image (1.1e-4 and 2.0e-4 seen). Photons
// placed otherwise differ by far more: at 24x24 and 5 passes, seeds 1 and 2 by 0.44,
// the guide on and off (seed 1) by 0.31.
TEST(EmissionGuide, SameSeedSameImage) {
    const Scene scene = loadScene(test::scenePath("sun_room.gltf"));
    test::gpuContext();
    RenderSettings s = small();
    s.width = 24;
    s.height = 24;
    auto render = [&] {
        Renderer r(scene, s);
        for (int i = 0; i < 5; ++i) r.renderPass();
        return r.image().rgb;
    };
    const std::vector<float> a = render(), b = render();
    ASSERT_EQ(a.size(), b.size());
    double diff = 0, total = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        diff += std::abs(a[i] - b[i]);
        total += a[i];
    }
    EXPECT_LT(diff / total, 1e-3);
}

// Area lights emit unguided, and by default point lights too: the plan says so and
// compiles no guide.
TEST(EmissionGuide, OnlySunsAreGuidedByDefault) {
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    test::gpuContext();
    Renderer r(scene, small());
    EXPECT_FALSE(r.plan().emissionGuide);
    const Scene point = loadScene(test::scenePath("caustic_ring.gltf"));
    EXPECT_FALSE(Renderer(point, small()).plan().emissionGuide);
    RenderSettings all = small();
    all.emissionGuide = EmissionGuideMode::kAll;
    EXPECT_TRUE(Renderer(point, all).plan().emissionGuide);
    const Scene sun = loadScene(test::scenePath("sun_room.gltf"));
    Renderer guided(sun, small());
    EXPECT_TRUE(guided.plan().emissionGuide);
    RenderSettings off = small();
    off.emissionGuide = EmissionGuideMode::kOff;
    Renderer unguided(sun, off);
    EXPECT_FALSE(unguided.plan().emissionGuide);
}

}  // namespace
}  // namespace pf
