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
    f.mirror = true;
    f.glass = true;
    return f;
}

}  // namespace

TEST(RenderPlan, DefaultEstimatorIsSppmAndSaysWhy) {
    const RenderPlan p = planRender(causticScene(), RenderSettings{});
    EXPECT_EQ(p.estimator, "sppm");
    EXPECT_TRUE(mentions(p, "estimator 'sppm' (the default)"));
    EXPECT_TRUE(mentions(p, "-th nearest photon"));
    EXPECT_EQ(p.toJson()["estimator"], "sppm");
}

TEST(RenderPlan, OtherEstimatorsAreNamed) {
    RenderSettings s;
    s.estimator = "progressive";
    EXPECT_TRUE(mentions(planRender(causticScene(), s), "one scene-wide radius"));
    s.estimator = "knn";
    EXPECT_TRUE(mentions(planRender(causticScene(), s), "estimator 'knn'"));
    s.photons = 0;
    EXPECT_EQ(planRender(causticScene(), s).estimator, "");  // no photons, no estimator
}

TEST(RenderPlan, CausticMapOffSendsCausticPhotonsToTheGlobalMap) {
    RenderSettings s;
    s.causticMap = "off";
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
