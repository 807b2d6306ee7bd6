// The settings that make a batch frame, rendered: a cameraTransform equal to camera 0's
// pose renders camera 0's image, a yfov renders as a camera with that field of view, and
// an animated scene at time t renders as the same
// scene with its nodes placed statically at the pose the glTF spec gives for t
// (computed here analytically, not by the loader). Also: NEAREST texture filtering
// gives flat texels where bilinear filtering blends them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "common/error.h"
#include "render/renderer.h"
#include "render/settings_pose.h"
#include "scene/camera_selection.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/render_image.h"
#include "support/scene_builder.h"
#include "support/test_paths.h"

namespace pf {
namespace {

RenderSettings small() {
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.passes = 2;
    s.photons = 0;
    return s;
}

struct Difference {
    double meanAbs = 0;     // over all channels
    double meanValue = 0;   // of the first image
    double differing = 0;   // fraction of pixels off by more than 1% of the image mean
};

Difference compare(const Image& a, const Image& b) {
    EXPECT_EQ(a.rgb.size(), b.rgb.size());
    Difference d;
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        d.meanAbs += std::abs(double(a.rgb[i]) - b.rgb[i]);
        d.meanValue += a.rgb[i];
    }
    d.meanAbs /= double(a.rgb.size());
    d.meanValue /= double(a.rgb.size());
    const size_t pixels = a.rgb.size() / 3;
    for (size_t p = 0; p < pixels; ++p) {
        double off = 0;
        for (int c = 0; c < 3; ++c) off = std::max(off, std::abs(double(a.rgb[3 * p + c]) - b.rgb[3 * p + c]));
        d.differing += off > 0.01 * d.meanValue;
    }
    d.differing /= double(pixels);
    return d;
}

// Equal within rounding: a few edge pixels may flip, the image as a whole may not move.
void expectSameImage(const Image& a, const Image& b) {
    const Difference d = compare(a, b);
    EXPECT_GT(d.meanValue, 0.0);
    EXPECT_LT(d.meanAbs, 1e-3 * d.meanValue) << "mean |a - b| " << d.meanAbs << " of mean " << d.meanValue;
    EXPECT_LE(d.differing, 0.02) << "fraction of pixels that differ";
}

void expectDifferentImage(const Image& a, const Image& b) {
    const Difference d = compare(a, b);
    EXPECT_GT(d.meanAbs, 1e-2 * d.meanValue) << "the images should differ";
}

std::array<double, 16> columnMajor(const glm::mat4& m) {
    std::array<double, 16> out{};
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) out[size_t(4 * c + r)] = m[c][r];
    return out;
}

nlohmann::json readJson(const std::filesystem::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

Scene loadJson(const nlohmann::json& doc, const LoadOptions& options = {}) {
    const std::string text = doc.dump();
    return loadSceneFromMemory({reinterpret_cast<const uint8_t*>(text.data()), text.size()},
                               test::scenePath(""), options);
}

int nodeNamed(const nlohmann::json& doc, const std::string& name) {
    for (size_t i = 0; i < doc["nodes"].size(); ++i)
        if (doc["nodes"][i].value("name", "") == name) return int(i);
    throw std::runtime_error("no node " + name);
}

TEST(FrameSettings, CameraTransformOfCameraZeroRendersCameraZero) {
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    RenderSettings s = small();
    s.camera = 0;
    const Image camera0 = test::renderImage(scene, s);
    s.cameraTransform = columnMajor(scene.cameras[0].worldFromCamera);
    expectSameImage(camera0, test::renderImage(scene, s));

    // A pose elsewhere is another image (the test can fail): one step to the left.
    glm::mat4 moved = scene.cameras[0].worldFromCamera;
    moved[3] += glm::vec4(-0.4f, 0.0f, 0.0f, 0.0f);
    s.cameraTransform = columnMajor(moved);
    expectDifferentImage(camera0, test::renderImage(scene, s));
}

// yfov replaces the camera's field of view (an interactive view's zoom): the scene
// rendered with yfov = Y is the scene whose camera 0 has yfov Y, and not the scene at
// its own field of view.
TEST(FrameSettings, YfovRendersAsTheCameraWithThatFieldOfView) {
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    RenderSettings s = small();
    s.camera = 0;
    const Image own = test::renderImage(scene, s);
    const double zoomed = 0.8 * scene.cameras[0].yfov;
    Scene narrower = scene;
    narrower.cameras[0].yfov = float(zoomed);
    const Image want = test::renderImage(narrower, s);
    s.yfov = zoomed;
    const Image got = test::renderImage(scene, s);
    expectSameImage(want, got);
    expectDifferentImage(own, got);
}

TEST(FrameSettings, CameraTransformKeepsTheFramingProjectionWithoutCameras) {
    const Material white;
    test::SceneBuilder b;
    const uint32_t m = b.material(white);
    Material glow;
    glow.emission = glm::vec3(2.0f);
    const uint32_t light = b.material(glow);
    b.quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, m);
    b.quad({-0.3f, -0.3f, 0.5f}, {-0.3f, 0.3f, 0.5f}, {0.3f, 0.3f, 0.5f}, {0.3f, -0.3f, 0.5f}, light);
    const Scene scene = b.build();
    RenderSettings s = small();
    const Image framing = test::renderImage(scene, s);
    const Camera fallback = selectCamera(scene, -1, float(s.width) / float(s.height));
    ASSERT_TRUE(fallback.isDefault);
    s.cameraTransform = columnMajor(fallback.worldFromCamera);
    expectSameImage(framing, test::renderImage(scene, s));
}

TEST(FrameSettings, AnimatedSceneAtTimeTRendersAsTheStaticPose) {
    const nlohmann::json doc = readJson(test::scenePath("animated_box.gltf"));
    const nlohmann::json& a = doc["scenes"][0]["extras"];
    const double t = 0.5, s = t / a["duration"].get<double>();
    auto lerp = [&](const char* from, const char* to, double w) {
        nlohmann::json out = nlohmann::json::array();
        for (int i = 0; i < 3; ++i) {
            const double f = a[from][i].get<double>(), e = a[to][i].get<double>();
            out.push_back(f + w * (e - f));
        }
        return out;
    };
    // glTF at t: LINEAR translation; slerp of identity to a turn about +y is the turn
    // scaled by s; CUBICSPLINE with zero tangents is the Hermite ease 3s^2 - 2s^3.
    const double angle = s * a["boxTurnDegrees"].get<double>() * std::numbers::pi / 180.0;
    nlohmann::json posed = doc;
    posed.erase("animations");
    nlohmann::json& box = posed["nodes"][size_t(nodeNamed(doc, "moving_box"))];
    box["translation"] = lerp("boxFrom", "boxTo", s);
    box["rotation"] = {0.0, std::sin(angle / 2), 0.0, std::cos(angle / 2)};
    posed["nodes"][size_t(nodeNamed(doc, "camera"))]["translation"] =
        lerp("cameraFrom", "cameraTo", 3 * s * s - 2 * s * s * s);

    RenderSettings settings = small();
    settings.time = t;
    const Scene animated = loadJson(doc, loadOptionsFor(settings));
    const Scene stillLife = loadJson(posed);
    EXPECT_TRUE(stillLife.warnings.empty()) << stillLife.warnings.front();
    ASSERT_EQ(animated.triangleCount(), stillLife.triangleCount());
    const Image moving = test::renderImage(animated, settings);
    RenderSettings rest = small();
    expectSameImage(test::renderImage(stillLife, rest), moving);

    // At rest the box and camera are elsewhere: another image (the test can fail).
    const Scene atRest = loadJson(doc);
    expectDifferentImage(test::renderImage(atRest, rest), moving);
}

TEST(FrameSettings, RendererRefusesASceneLoadedInAnotherPose) {
    const Scene atRest = loadScene(test::scenePath("animated_box.gltf"));
    RenderSettings s = small();
    s.time = 1.0;
    try {
        Renderer r(atRest, s);
        ADD_FAILURE() << "no SettingsError";
    } catch (const SettingsError& e) {
        EXPECT_NE(std::string(e.what()).find("but it was loaded at rest"), std::string::npos) << e.what();
    }
}

// Pixels whose footprint stays inside one texel (away from the middle lines, where the
// 2x2 checker's cells meet) and match one of the two texel values.
double flatFraction(const Image& img, double dark, double light) {
    size_t inside = 0, flat = 0;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            if (std::abs(x + 0.5 - img.width / 2.0) < 1.5 || std::abs(y + 0.5 - img.height / 2.0) < 1.5) continue;
            ++inside;
            const double v = img.at(x, y, 1);
            flat += std::abs(v - dark) < 2e-3 * light || std::abs(v - light) < 2e-3 * light;
        }
    }
    return double(flat) / double(inside);
}

TEST(FrameSettings, NearestMagFilterGivesFlatTexels) {
    const nlohmann::json doc = readJson(test::scenePath("nearest_checker.gltf"));
    const double dark = doc["scenes"][0]["extras"]["darkLinear"], light = doc["scenes"][0]["extras"]["lightLinear"];
    const Scene nearest = loadJson(doc);
    ASSERT_EQ(nearest.textures.size(), 1u);
    EXPECT_TRUE(nearest.textures[0].nearest);
    const Image flat = test::renderImage(nearest, small());
    EXPECT_GT(flatFraction(flat, dark, light), 0.98);
    // Both texels show, in four quadrants.
    EXPECT_NEAR(flat.at(4, 4, 1), flat.at(27, 19, 1), 2e-3);
    EXPECT_NEAR(flat.at(27, 4, 1), flat.at(4, 19, 1), 2e-3);
    EXPECT_GT(std::abs(flat.at(4, 4, 1) - flat.at(27, 4, 1)), 0.5);

    // The same file with LINEAR filters blends the four texels almost everywhere.
    nlohmann::json linear = doc;
    linear["samplers"][0]["magFilter"] = 9729;
    linear["samplers"][0]["minFilter"] = 9729;
    const Scene bilinear = loadJson(linear);
    EXPECT_FALSE(bilinear.textures[0].nearest);
    EXPECT_LT(flatFraction(test::renderImage(bilinear, small()), dark, light), 0.5);
}

}  // namespace
}  // namespace pf
