// The render plan names its estimator and says why (photonfarm info prints it), and
// says where caustic photons go without a caustic map.
#include <gtest/gtest.h>

#include <algorithm>

#include "render/render_plan.h"

namespace pf {
namespace {

bool mentions(const RenderPlan& p, const std::string& text) {
    return std::any_of(p.reasons.begin(), p.reasons.end(),
                       [&](const std::string& r) { return r.find(text) != std::string::npos; });
}

SceneFeatures causticScene() {
    SceneFeatures f;
    f.lights = true;
    f.pointLit = true;
    f.mirror = true;
    f.glass = true;
    return f;
}

}  // namespace

// The default estimates each map with what suits it: SPPM for the caustic map (light
// concentrated into small bright shapes), PPPM for the smooth global map.
TEST(RenderPlan, DefaultEstimatorIsChosenPerMapAndSaysWhy) {
    const RenderPlan p = planRender(causticScene(), RenderSettings{});
    EXPECT_EQ(p.estimator, Estimator::kAuto);
    EXPECT_EQ(p.causticEstimator, Estimator::kSppm);
    EXPECT_EQ(p.globalEstimator, Estimator::kProgressive);
    EXPECT_TRUE(mentions(p, "estimator 'auto' (the default)"));
    EXPECT_TRUE(mentions(p, "-th nearest photon"));
    EXPECT_EQ(p.toJson()["causticEstimator"], "sppm");
    EXPECT_EQ(p.toJson()["globalEstimator"], "progressive");
    // Without a caustic map every photon is in the global map, and so is its estimator.
    SceneFeatures diffuse;
    diffuse.lights = true;
    const RenderPlan room = planRender(diffuse, RenderSettings{});
    EXPECT_FALSE(room.causticEstimator);
    EXPECT_EQ(room.toJson()["causticEstimator"], "");
    EXPECT_EQ(room.globalEstimator, Estimator::kProgressive);
    // An area light's caustics are blurred by its extent: PPPM for them too.
    SceneFeatures areaLit = causticScene();
    areaLit.pointLit = false;
    const RenderPlan box = planRender(areaLit, RenderSettings{});
    EXPECT_EQ(box.causticEstimator, Estimator::kProgressive);
    EXPECT_TRUE(mentions(box, "caustic map by PPPM: area lights"));
    RenderSettings both;
    both.estimator = Estimator::kSppm;
    EXPECT_EQ(planRender(causticScene(), both).globalEstimator, Estimator::kSppm);
    EXPECT_EQ(planRender(areaLit, both).causticEstimator, Estimator::kSppm);
    EXPECT_EQ(mapEstimator(Estimator::kKnn, true, true), Estimator::kKnn);
}

TEST(RenderPlan, OtherEstimatorsAreNamed) {
    RenderSettings s;
    s.estimator = Estimator::kProgressive;
    EXPECT_TRUE(mentions(planRender(causticScene(), s), "one scene-wide radius"));
    s.estimator = Estimator::kKnn;
    EXPECT_TRUE(mentions(planRender(causticScene(), s), "estimator 'knn'"));
    s.photons = 0;
    EXPECT_FALSE(planRender(causticScene(), s).estimator);  // no photons, no estimator
    EXPECT_EQ(planRender(causticScene(), s).toJson()["estimator"], "");
}

TEST(RenderPlan, CausticMapOffSendsCausticPhotonsToTheGlobalMap) {
    RenderSettings s;
    s.causticMap = CausticMapMode::kOff;
    const RenderPlan p = planRender(causticScene(), s);
    EXPECT_FALSE(p.causticMap);
    EXPECT_TRUE(mentions(p, "caustic photons go to the global map"));
}

// Eye paths only continue at mirrors and glass: without them the wavefront runs one
// bounce round (two with final gather), not maxDepth rounds of empty dispatches.
TEST(RenderPlan, EyeDepthFollowsTheScene) {
    RenderSettings s;
    s.maxDepth = 8;
    EXPECT_EQ(planRender(causticScene(), s).eyeDepth, 8u);
    SceneFeatures mirrorOnly;
    mirrorOnly.lights = mirrorOnly.mirror = true;
    EXPECT_EQ(planRender(mirrorOnly, s).eyeDepth, 8u);
    SceneFeatures diffuse;
    diffuse.lights = true;
    const RenderPlan p = planRender(diffuse, s);
    EXPECT_EQ(p.eyeDepth, 1u);
    EXPECT_TRUE(mentions(p, "eye paths end at their first hit"));
    EXPECT_EQ(p.toJson()["eyeDepth"], 1);
    s.finalGather = 4;
    EXPECT_EQ(planRender(diffuse, s).eyeDepth, 2u) << "the gather rays' hits are a round of their own";
    s.maxDepth = 1;
    EXPECT_EQ(planRender(diffuse, s).eyeDepth, 1u) << "never deeper than maxDepth";
    s.photons = 0;
    s.finalGather = 0;
    s.maxDepth = 8;
    EXPECT_EQ(planRender(diffuse, s).eyeDepth, 1u) << "direct light only";
}

}  // namespace pf

namespace pf {

// A scene with a GGX lobe compiles the microfacet code and gives its glossy hits'
// emission rays a round of their own; one without it compiles none of it.
TEST(RenderPlan, CompilesMicrofacetCodeOnlyForScenesThatHaveIt) {
    SceneFeatures plain;
    plain.lights = true;
    const RenderPlan without = planRender(plain, RenderSettings{});
    EXPECT_EQ(without.toJson()["variant"]["HAS_MICROFACET"], "0");
    EXPECT_EQ(without.eyeDepth, 1u);
    EXPECT_TRUE(mentions(without, "no microfacet code"));
    SceneFeatures glossy = plain;
    glossy.microfacet = true;
    const RenderPlan with = planRender(glossy, RenderSettings{});
    EXPECT_EQ(with.toJson()["variant"]["HAS_MICROFACET"], "1");
    EXPECT_EQ(with.eyeDepth, 2u);
    EXPECT_TRUE(mentions(with, "microfacet code compiled"));
}

}  // namespace pf

namespace pf {

// Normal maps are compiled only for scenes with a normal texture, and the plan says so.
TEST(RenderPlan, CompilesNormalMappingOnlyForScenesThatHaveIt) {
    SceneFeatures plain;
    plain.lights = true;
    plain.textures = true;
    const RenderPlan without = planRender(plain, RenderSettings{});
    EXPECT_EQ(without.toJson()["variant"]["HAS_NORMAL_MAP"], "0");
    EXPECT_TRUE(mentions(without, "no normal-map code"));
    SceneFeatures bumpy = plain;
    bumpy.normalMap = true;
    const RenderPlan with = planRender(bumpy, RenderSettings{});
    EXPECT_EQ(with.toJson()["variant"]["HAS_NORMAL_MAP"], "1");
    EXPECT_TRUE(mentions(with, "normal mapping compiled"));
}

}  // namespace pf

namespace pf {

// The traversal's alpha test only for scenes with MASK or BLEND materials.
TEST(RenderPlan, CompilesTheAlphaTestOnlyForScenesThatHaveIt) {
    SceneFeatures plain;
    plain.lights = true;
    const RenderPlan without = planRender(plain, RenderSettings{});
    EXPECT_EQ(without.toJson()["variant"]["HAS_ALPHA_MASK"], "0");
    EXPECT_TRUE(mentions(without, "no alpha test"));
    SceneFeatures cut = plain;
    cut.alphaMask = true;
    const RenderPlan with = planRender(cut, RenderSettings{});
    EXPECT_EQ(with.toJson()["variant"]["HAS_ALPHA_MASK"], "1");
    EXPECT_TRUE(mentions(with, "alpha test compiled"));
    EXPECT_EQ(with.toJson()["variant"]["HAS_EMISSIVE_TEXTURE"], "0");
    SceneFeatures screen = plain;
    screen.emissiveTexture = true;
    EXPECT_EQ(planRender(screen, RenderSettings{}).toJson()["variant"]["HAS_EMISSIVE_TEXTURE"], "1");
    EXPECT_TRUE(mentions(planRender(screen, RenderSettings{}), "emissive textures compiled"));
}

}  // namespace pf
