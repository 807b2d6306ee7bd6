// glTF animations evaluated at a time: analytic checks of each interpolation through
// real glTF documents (the loader places the animated node, the test reads the
// world-space triangle back), clamping at both ends, cameras and parents that move,
// animation selection, and a clear SceneError for every malformed animation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "gltf_test_builder.h"
#include "scene/gltf_animation.h"
#include "scene/scene_summary.h"

namespace pf {
namespace {

using test::GltfBuilder;

// A unit triangle on node `node` (a root) with the given TRS; returns the node.
int animatedTriangle(GltfBuilder& b, nlohmann::json node = nlohmann::json::object()) {
    node["mesh"] = b.addMesh(b.addVec3(test::unitTriangle()));
    return b.addNode(node);
}

Scene at(const GltfBuilder& b, std::optional<double> time, int animation = -1) {
    LoadOptions options;
    options.pose = {time, animation};
    return test::loadText(b.gltfEmbedded(), options);
}

// Where the triangle's first corner (the node's origin) and second ((1, 0, 0)) went.
glm::vec3 origin(const Scene& s) { return s.positions[0]; }
glm::vec3 xAxis(const Scene& s) { return s.positions[1] - s.positions[0]; }

void expectNear(glm::vec3 got, glm::vec3 want, float eps = 1e-5f) {
    EXPECT_NEAR(got.x, want.x, eps);
    EXPECT_NEAR(got.y, want.y, eps);
    EXPECT_NEAR(got.z, want.z, eps);
}

TEST(GltfAnimation, LinearTranslationAtMidTime) {
    GltfBuilder b;
    const int node = animatedTriangle(b);
    b.addAnimation(node, "translation", {0.0f, 2.0f}, {0, 0, 0, 4, 2, -6});
    expectNear(origin(at(b, 1.0)), {2, 1, -3});
    expectNear(origin(at(b, 0.5)), {1, 0.5f, -1.5f});
    EXPECT_EQ(at(b, 0.5).pose.time, 0.5);
}

TEST(GltfAnimation, SlerpHalfwayIsTheAnalyticRotation) {
    // Identity to 120 degrees about z: halfway is 60 degrees (a linear blend of the
    // quaternions, normalised, would be too; the quarter point tells them apart).
    const double full = 2.0 * std::numbers::pi / 3.0;
    const float s = float(std::sin(full / 2)), c = float(std::cos(full / 2));
    for (float sign : {1.0f, -1.0f}) {  // -q is the same rotation: the shorter arc either way
        SCOPED_TRACE(sign);
        GltfBuilder b;
        const int node = animatedTriangle(b);
        b.addAnimation(node, "rotation", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0, sign * s, sign * c});
        for (double t : {0.5, 0.25}) {
            const double angle = full * t;
            expectNear(xAxis(at(b, t)), {float(std::cos(angle)), float(std::sin(angle)), 0.0f});
        }
    }
}

TEST(GltfAnimation, SlerpOfSampledQuaternionsMatchesGlm) {
    gltf::AnimationSampler sampler;
    sampler.width = 4;
    sampler.input = {0.0, 1.0};
    const glm::dquat a = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3)));
    const glm::dquat q = glm::angleAxis(2.0, glm::normalize(glm::dvec3(-1, 0, 2)));
    sampler.output = {a.x, a.y, a.z, a.w, q.x, q.y, q.z, q.w};
    const std::vector<double> v = gltf::sampleAt(sampler, 0.3, true);
    const glm::dquat want = glm::slerp(a, q, 0.3);
    EXPECT_NEAR(std::abs(v[0] * want.x + v[1] * want.y + v[2] * want.z + v[3] * want.w), 1.0, 1e-12);
    EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3], 1.0, 1e-12);
}

TEST(GltfAnimation, StepHoldsUntilTheNextKey) {
    GltfBuilder b;
    const int node = animatedTriangle(b);
    b.addAnimation(node, "translation", {0.0f, 1.0f, 2.0f}, {0, 0, 0, 1, 0, 0, 5, 0, 0}, "STEP");
    expectNear(origin(at(b, 0.99)), {0, 0, 0});
    expectNear(origin(at(b, 1.0)), {1, 0, 0});
    expectNear(origin(at(b, 1.99)), {1, 0, 0});
    expectNear(origin(at(b, 2.0)), {5, 0, 0});
}

TEST(GltfAnimation, CubicSplineMatchesTheHermiteFormula) {
    // Keys (in-tangent, value, out-tangent): x goes 0 -> 4 over [0, 2].
    const auto hermite = [](double s, double p0, double m0, double p1, double m1) {
        return (2 * s * s * s - 3 * s * s + 1) * p0 + (s * s * s - 2 * s * s + s) * m0 +
               (-2 * s * s * s + 3 * s * s) * p1 + (s * s * s - s * s) * m1;
    };
    {
        GltfBuilder b;  // zero tangents
        const int node = animatedTriangle(b);
        b.addAnimation(node, "translation", {0.0f, 2.0f}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 4, 0, 0, 0, 0, 0},
                       "CUBICSPLINE");
        for (double t : {0.5, 1.0, 1.7}) expectNear(origin(at(b, t)), {float(hermite(t / 2, 0, 0, 4, 0)), 0, 0});
        EXPECT_NEAR(origin(at(b, 0.5)).x, 0.625f, 1e-6f);  // 4 (3 s^2 - 2 s^3), s = 1/4
    }
    {
        GltfBuilder b;  // tangents are scaled by the key interval (2 s here)
        const int node = animatedTriangle(b);
        b.addAnimation(node, "translation", {0.0f, 2.0f},
                       {9, 9, 9, 0, 0, 0, 1.5f, 0, 0, -3, 0, 0, 4, 0, 0, 9, 9, 9}, "CUBICSPLINE");
        for (double t : {0.5, 1.3})
            expectNear(origin(at(b, t)), {float(hermite(t / 2, 0, 2 * 1.5, 4, 2 * -3.0)), 0, 0});
    }
}

TEST(GltfAnimation, ClampsBeforeTheFirstAndAfterTheLastKey) {
    GltfBuilder b;
    const int node = animatedTriangle(b, {{"translation", {7, 7, 7}}});
    b.addAnimation(node, "translation", {1.0f, 3.0f}, {1, 0, 0, 3, 0, 0});
    expectNear(origin(at(b, 0.0)), {1, 0, 0});
    expectNear(origin(at(b, 0.5)), {1, 0, 0});
    expectNear(origin(at(b, 3.0)), {3, 0, 0});
    expectNear(origin(at(b, 1000.0)), {3, 0, 0});
    // At rest the node keeps its own translation, and the load says the animation waits.
    const Scene rest = at(b, std::nullopt);
    expectNear(origin(rest), {7, 7, 7});
    EXPECT_TRUE(test::hasWarning(rest, "1 animation not applied: no time given"));
}

TEST(GltfAnimation, UnanimatedPathsKeepTheNodesOwnTrs) {
    GltfBuilder b;
    const int node = animatedTriangle(b, {{"translation", {0, 0, 5}}, {"scale", {2, 2, 2}}});
    b.addAnimation(node, "rotation", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0, 1, 0});  // to 180 degrees about z
    const Scene s = at(b, 0.5);
    expectNear(origin(s), {0, 0, 5});
    expectNear(xAxis(s), {0, 2, 0});
}

TEST(GltfAnimation, ChildrenFollowAnAnimatedParent) {
    GltfBuilder b;
    const int mesh = b.addMesh(b.addVec3(test::unitTriangle()));
    const int child = b.addNode({{"mesh", mesh}, {"translation", {0, 1, 0}}}, false);
    const int parent = b.addNode({{"children", {child}}});
    b.addAnimation(parent, "translation", {0.0f, 1.0f}, {0, 0, 0, 10, 0, 0});
    expectNear(origin(at(b, 0.25)), {2.5f, 1, 0});
}

TEST(GltfAnimation, AnAnimatedCameraMoves) {
    GltfBuilder b;
    animatedTriangle(b);
    b.doc()["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}}};
    const int camera = b.addNode({{"camera", 0}, {"translation", {0, 0, 3}}});
    b.addAnimation(camera, "translation", {0.0f, 4.0f}, {0, 0, 3, 0, 0, 11});
    const Scene s = at(b, 1.0);
    ASSERT_EQ(s.cameras.size(), 1u);
    expectNear(glm::vec3(s.cameras[0].worldFromCamera[3]), {0, 0, 5});
    EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.7f);
    expectNear(glm::vec3(at(b, std::nullopt).cameras[0].worldFromCamera[3]), {0, 0, 3});
}

TEST(GltfAnimation, PlaysOneAnimationOrAllOfThem) {
    GltfBuilder b;
    const int first = animatedTriangle(b);
    const int second = animatedTriangle(b);
    b.addAnimation(first, "translation", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0});
    b.addAnimation(second, "translation", {0.0f, 1.0f}, {0, 0, 0, 0, 1, 0});
    auto corner = [](const Scene& s, int triangle) { return s.positions[size_t(3 * triangle)]; };
    const Scene all = at(b, 1.0, -1), one = at(b, 1.0, 1);
    expectNear(corner(all, 0), {1, 0, 0});
    expectNear(corner(all, 1), {0, 1, 0});
    expectNear(corner(one, 0), {0, 0, 0});
    expectNear(corner(one, 1), {0, 1, 0});
    EXPECT_SCENE_ERROR(at(b, 1.0, 2), "animation 2 is out of range: the scene has 2 animations (-1 plays them all)");
    EXPECT_SCENE_ERROR(at(b, std::nullopt, 5), "animation 5 is out of range");
}

TEST(GltfAnimation, ATimeWithoutAnimationsIsAWarning) {
    GltfBuilder b;
    animatedTriangle(b);
    EXPECT_TRUE(test::hasWarning(at(b, 2.0), "the scene has no animations: rendered at rest"));
    EXPECT_SCENE_ERROR(at(b, 1.0, 0), "animation 0 is out of range: the scene has 0 animations");
}

TEST(GltfAnimation, NormalizedIntegerRotationsAreDecoded) {
    GltfBuilder b;
    const int node = animatedTriangle(b);
    // 90 degrees about z as normalized signed shorts: (0, 0, 0.7071, 0.7071) both keys.
    const int16_t h = int16_t(std::lround(32767 * std::sqrt(0.5)));
    std::vector<uint8_t> bytes;
    for (int key = 0; key < 2; ++key)
        for (int16_t v : {int16_t(0), int16_t(0), h, h}) {
            bytes.push_back(uint8_t(v & 0xff));
            bytes.push_back(uint8_t((v >> 8) & 0xff));
        }
    b.addAnimation(node, "rotation", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0, 0, 1});
    b.doc()["animations"][0]["samplers"][0]["output"] = b.addRaw(bytes, 5122, 2, "VEC4", true);
    expectNear(xAxis(at(b, 0.5)), {0, 1, 0}, 1e-4f);

    b.doc()["accessors"].back().erase("normalized");
    EXPECT_SCENE_ERROR(at(b, 0.5), "integer components must be normalized");
}

TEST(GltfAnimation, UnknownPathsAreAWarning) {
    GltfBuilder b;
    const int node = animatedTriangle(b, {{"translation", {0, 0, 1}}});
    b.addAnimation(node, "translation", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0});
    b.doc()["animations"][0]["channels"][0]["target"]["path"] = "pointer";
    const Scene s = at(b, 0.5);
    EXPECT_TRUE(test::hasWarning(s, "animates 'pointer', not translation, rotation, scale or weights"));
    expectNear(origin(s), {0, 0, 1});  // the node is not moved
}

TEST(GltfAnimation, MorphTargetWeightsAreAWarning) {
    GltfBuilder b;
    const int node = animatedTriangle(b);
    b.addAnimation(node, "weights", {0.0f, 1.0f}, {0, 1});
    const Scene s = at(b, 0.5);
    EXPECT_TRUE(test::hasWarning(s, "animates morph target weights")) << s.warnings.size();
    ASSERT_EQ(s.animations.size(), 1u);
    EXPECT_DOUBLE_EQ(s.animations[0].end, 1.0);
}

// Each corruption of a valid animation, and the words its SceneError must contain.
TEST(GltfAnimation, MalformedAnimationsAreSceneErrors) {
    struct Case {
        const char* name;
        std::function<void(GltfBuilder&)> corrupt;
        const char* message;
    };
    const std::vector<Case> cases = {
        {"sampler index", [](GltfBuilder& b) { b.doc()["animations"][0]["channels"][0]["sampler"] = 3; },
         "animation 0 channel 0: sampler 3 out of range (the animation has 1 samplers)"},
        {"target node", [](GltfBuilder& b) { b.doc()["animations"][0]["channels"][0]["target"]["node"] = 42; },
         "target node 42 out of range"},
        {"interpolation",
         [](GltfBuilder& b) { b.doc()["animations"][0]["samplers"][0]["interpolation"] = "BEZIER"; },
         "interpolation 'BEZIER' is not LINEAR, STEP or CUBICSPLINE"},
        {"output count", [](GltfBuilder& b) { b.doc()["accessors"].back()["count"] = 1; },
         "has 1 elements for 2 keyframes, expected 2"},
        {"cubic count",
         [](GltfBuilder& b) { b.doc()["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE"; },
         "expected 6 (CUBICSPLINE: in-tangent, value, out-tangent per keyframe)"},
        {"input accessor", [](GltfBuilder& b) { b.doc()["animations"][0]["samplers"][0]["input"] = 99; },
         "accessor 99 (animation 0 sampler 0 input): index out of range"},
        {"output type", [](GltfBuilder& b) { b.doc()["accessors"].back()["componentType"] = 5121; },
         "unsupported componentType 5121"},
        {"output vec4", [](GltfBuilder& b) { b.doc()["accessors"].back()["type"] = "VEC4"; },
         "type is VEC4, expected VEC3"},
        {"times order",
         [](GltfBuilder& b) {
             const int times = b.addFloats({1.0f, 1.0f}, "SCALAR");
             b.doc()["animations"][0]["samplers"][0]["input"] = times;
         },
         "keyframe times must increase strictly"},
        {"matrix node",
         [](GltfBuilder& b) {
             b.doc()["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
         },
         "has a matrix; glTF allows only TRS properties on animated nodes"},
        {"nan time",
         [](GltfBuilder& b) {
             const int times = b.addFloats({0.0f, std::nanf("")}, "SCALAR");
             b.doc()["animations"][0]["samplers"][0]["input"] = times;
         },
         "a keyframe time is not finite"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder b;
        const int node = animatedTriangle(b);
        b.addAnimation(node, "translation", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0});
        c.corrupt(b);
        EXPECT_SCENE_ERROR(at(b, 0.5), c.message);
        EXPECT_SCENE_ERROR(at(b, std::nullopt), c.message);  // broken at rest too
    }
}

TEST(GltfAnimation, TheSummaryListsAnimations) {
    GltfBuilder b;
    const int node = animatedTriangle(b);
    b.addAnimation(node, "translation", {0.0f, 2.5f}, {0, 0, 0, 1, 0, 0});
    b.doc()["animations"][0]["name"] = "slide";
    const nlohmann::json summary = describeScene(at(b, 1.0));
    ASSERT_EQ(summary["animations"].size(), 1u);
    EXPECT_EQ(summary["animations"][0]["name"], "slide");
    EXPECT_DOUBLE_EQ(summary["animations"][0]["duration"].get<double>(), 2.5);
    EXPECT_EQ(summary["animations"][0]["channels"], 1);
    EXPECT_EQ(summary["pose"]["time"], 1.0);
    EXPECT_TRUE(describeScene(at(b, std::nullopt))["pose"]["time"].is_null());
}

}  // namespace
}  // namespace pf
