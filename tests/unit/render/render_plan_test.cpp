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

}  // namespace pf
