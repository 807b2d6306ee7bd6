// The render passes (RenderSettings::renderPasses, render/first_hit_passes.h,
// docs/render_passes.md) against analytic answers: a camera at the origin looking down
// -z at two planes facing it, x < 0 at z = -2 (material 0, node 7) and x > 0 at z = -3
// (material 1, node 9), both below y = 0; the upper half of the image sees nothing.
// An even image width puts x = 0 on a pixel border, so no pixel mixes the planes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "api/device_memory.h"
#include "gl/gpu_types.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "support/gpu_context.h"
#include "support/scene_builder.h"

namespace pf {
namespace {

constexpr int kWidth = 16, kHeight = 8;
constexpr float kYfov = 1.0f;
const glm::vec3 kLeftColour(0.2f, 0.5f, 0.8f), kRightColour(0.9f, 0.3f, 0.1f);

const std::vector<RenderPass> kAllPasses = {RenderPass::kDepth,           RenderPass::kNormal,
                                            RenderPass::kPosition,        RenderPass::kAlbedo,
                                            RenderPass::kDenoisingNormal, RenderPass::kObjectIndex,
                                            RenderPass::kMaterialIndex};

Scene twoPlanes() {
    test::SceneBuilder b;
    Material left, right;
    left.baseColor = kLeftColour;
    right.baseColor = kRightColour;
    const uint32_t l = b.material(left), r = b.material(right);
    b.quad({-20, -20, -2}, {0, -20, -2}, {0, 0, -2}, {-20, 0, -2}, l);
    b.quad({0, -20, -3}, {30, -20, -3}, {30, 0, -3}, {0, 0, -3}, r);
    PunctualLight light;
    light.position = {0, 1, -1};
    light.intensity = glm::vec3(2.0f);
    b.light(light);
    b.camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, kYfov);
    Scene scene = b.build();
    scene.nodeIndex = {7, 7, 9, 9};  // as the glTF loader fills it, a node per triangle
    return scene;
}

RenderSettings settingsWith(std::vector<RenderPass> passes, int photons = 0) {
    RenderSettings s;
    s.width = kWidth;
    s.height = kHeight;
    s.passes = 4;
    s.photons = photons;
    s.renderPasses = std::move(passes);
    return s;
}

Image renderWith(const Scene& scene, const RenderSettings& s) {
    test::gpuContext();
    Renderer r(scene, s);
    for (int i = 0; i < s.passes; ++i) r.renderPass();
    return r.image();
}

// Where the ray through pixel (x, y)'s centre meets the plane z = -d.
glm::vec3 centreOnPlane(int x, int y, float d) {
    const float tanHalf = std::tan(0.5f * kYfov), aspect = float(kWidth) / float(kHeight);
    const float ndcX = (x + 0.5f) / kWidth * 2 - 1, ndcY = 1 - (y + 0.5f) / kHeight * 2;
    return {d * ndcX * tanHalf * aspect, d * ndcY * tanHalf, -d};
}

bool lower(int y) { return y >= kHeight / 2; }
bool leftHalf(int x) { return x < kWidth / 2; }

}  // namespace

// Cycles' Z: camera-space depth, the same across a plane facing the camera (2 and 3; the
// ray lengths grow to 2.5 and 3.8 at the corners), 1e10 where nothing was hit.
TEST(RenderPasses, DepthOfPlanesFacingTheCameraIsTheirDistance) {
    const Image img = renderWith(twoPlanes(), settingsWith({RenderPass::kDepth}));
    ASSERT_EQ(img.layers.size(), 1u);
    const ImageLayer* depth = img.layer("Depth");
    ASSERT_TRUE(depth);
    EXPECT_EQ(depth->channels, std::vector<std::string>{"Z"});
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const float expected = !lower(y) ? 1e10f : leftHalf(x) ? 2.0f : 3.0f;
            EXPECT_NEAR(depth->at(kWidth, x, y, 0), expected, expected * 1e-5f) << x << ", " << y;
        }
}

// World normal (0, 0, 1) on both planes, 0 where nothing was hit; the mean position of a
// pixel's samples lies on its plane within the pixel's footprint there (half a pixel
// from the centre's point at most).
TEST(RenderPasses, NormalAndPositionOfKnownPlanes) {
    const Image img = renderWith(twoPlanes(), settingsWith({RenderPass::kNormal, RenderPass::kPosition}));
    const ImageLayer *normal = img.layer("Normal"), *position = img.layer("Position");
    ASSERT_TRUE(normal && position);
    EXPECT_EQ(position->channels, (std::vector<std::string>{"X", "Y", "Z"}));
    const float tanHalf = std::tan(0.5f * kYfov);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            SCOPED_TRACE(testing::Message() << x << ", " << y);
            const bool hit = lower(y);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(normal->at(kWidth, x, y, c), hit && c == 2 ? 1.0f : 0.0f, 1e-5f);
            if (!hit) {
                for (int c = 0; c < 3; ++c) EXPECT_EQ(position->at(kWidth, x, y, c), 0.0f);
                continue;
            }
            const float d = leftHalf(x) ? 2.0f : 3.0f;
            const glm::vec3 centre = centreOnPlane(x, y, d);
            const float halfPixel = d * tanHalf / kHeight;  // square pixels: the same each way
            EXPECT_NEAR(position->at(kWidth, x, y, 0), centre.x, halfPixel * 1.001f);
            EXPECT_NEAR(position->at(kWidth, x, y, 1), centre.y, halfPixel * 1.001f);
            EXPECT_NEAR(position->at(kWidth, x, y, 2), -d, d * 1e-5f);
        }
}

// The index passes name the node and the material each pixel sees, -1 where none.
TEST(RenderPasses, IndexPassesNameTheNodeAndMaterialSeen) {
    const Image img = renderWith(twoPlanes(), settingsWith({RenderPass::kMaterialIndex, RenderPass::kObjectIndex}));
    ASSERT_EQ(img.layers.size(), 2u);
    EXPECT_EQ(img.layers[0].name, "IndexMA");  // in the order asked
    EXPECT_EQ(img.layers[1].name, "IndexOB");
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            SCOPED_TRACE(testing::Message() << x << ", " << y);
            EXPECT_EQ(img.layer("IndexOB")->at(kWidth, x, y, 0), !lower(y) ? -1.0f : leftHalf(x) ? 7.0f : 9.0f);
            EXPECT_EQ(img.layer("IndexMA")->at(kWidth, x, y, 0), !lower(y) ? -1.0f : leftHalf(x) ? 0.0f : 1.0f);
        }
    // A scene made in code without nodes: every object index is -1.
    Scene noNodes = twoPlanes();
    noNodes.nodeIndex.clear();
    const Image none = renderWith(noNodes, settingsWith({RenderPass::kObjectIndex}));
    ASSERT_TRUE(none.layer("IndexOB"));
    ASSERT_EQ(none.layer("IndexOB")->values.size(), size_t(kWidth) * kHeight);
    for (float v : none.layer("IndexOB")->values) EXPECT_EQ(v, -1.0f);
}

// The albedo of a diffuse wall is its base colour, whatever the light; 0 on a miss.
TEST(RenderPasses, AlbedoIsTheBaseColourOfADiffuseWall) {
    const Image img = renderWith(twoPlanes(), settingsWith({RenderPass::kAlbedo}, 2000));
    const ImageLayer* albedo = img.layer("Denoising Albedo");
    ASSERT_TRUE(albedo);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const glm::vec3 expected = !lower(y) ? glm::vec3(0.0f) : leftHalf(x) ? kLeftColour : kRightColour;
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(albedo->at(kWidth, x, y, c), expected[c], 1e-6f) << x << ", " << y;
        }
}

// Cycles' Denoising Albedo and Normal look through mirrors: a white mirror (metal, F = 1
// at every angle) that fills the view shows a wall behind the camera, and the albedo is
// the wall's base colour, the denoising normal the wall's (facing the ray, -z), while the
// normal and depth stay the mirror's (the first hit).
TEST(RenderPasses, AlbedoFollowsAMirrorToTheWallItShows) {
    const glm::vec3 wallColour(0.3f, 0.6f, 0.2f);
    test::SceneBuilder b;
    Material mirror, wall;
    mirror.baseColor = glm::vec3(1.0f);
    mirror.metallic = 1.0f;
    mirror.roughness = 0.0f;
    wall.baseColor = wallColour;
    const uint32_t m = b.material(mirror), w = b.material(wall);
    b.quad({-20, -20, -2}, {20, -20, -2}, {20, 20, -2}, {-20, 20, -2}, m);  // facing +z
    b.quad({-40, -40, 3}, {-40, 40, 3}, {40, 40, 3}, {40, -40, 3}, w);      // facing -z
    b.camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, kYfov);
    const Image img = renderWith(b.build(), settingsWith({RenderPass::kAlbedo, RenderPass::kNormal,
                                                          RenderPass::kDepth, RenderPass::kDenoisingNormal}));
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            SCOPED_TRACE(testing::Message() << x << ", " << y);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(img.layer("Denoising Albedo")->at(kWidth, x, y, c), wallColour[c], 1e-5f);
            EXPECT_NEAR(img.layer("Normal")->at(kWidth, x, y, 2), 1.0f, 1e-5f);
            EXPECT_NEAR(img.layer("Denoising Normal")->at(kWidth, x, y, 2), -1.0f, 1e-5f);
            EXPECT_NEAR(img.layer("Depth")->at(kWidth, x, y, 0), 2.0f, 1e-5f);
        }
}

// One multilayer EXR with Blender's channel names, read back by OpenImageIO with the
// values the renderer gave; half floats hold the indices exactly.
TEST(RenderPasses, ExrCarriesBlendersChannelNamesAndTheValues) {
    const Image img = renderWith(twoPlanes(), settingsWith(kAllPasses, 2000));
    const std::filesystem::path path = std::filesystem::temp_directory_path() / "pf_render_passes_test.exr";
    for (ExrPixelType type : {ExrPixelType::kFloat, ExrPixelType::kHalf}) {
        writeExr(path, img, {{"passes", "4"}}, type);
        int w = 0, h = 0;
        const auto channels = readChannels(path, &w, &h);
        EXPECT_EQ(w, kWidth);
        EXPECT_EQ(h, kHeight);
        std::set<std::string> names;
        for (const auto& [name, plane] : channels) names.insert(name);
        const std::set<std::string> expected = {
            "ViewLayer.Combined.R", "ViewLayer.Combined.G", "ViewLayer.Combined.B", "ViewLayer.Combined.A",
            "ViewLayer.Depth.Z", "ViewLayer.Normal.X", "ViewLayer.Normal.Y", "ViewLayer.Normal.Z",
            "ViewLayer.Position.X", "ViewLayer.Position.Y", "ViewLayer.Position.Z",
            "ViewLayer.Denoising Albedo.R", "ViewLayer.Denoising Albedo.G", "ViewLayer.Denoising Albedo.B",
            "ViewLayer.Denoising Normal.X", "ViewLayer.Denoising Normal.Y", "ViewLayer.Denoising Normal.Z",
            "ViewLayer.IndexOB.X", "ViewLayer.IndexMA.X"};
        EXPECT_EQ(names, expected);
        const float tolerance = type == ExrPixelType::kHalf ? 1e-3f : 0.0f;
        for (size_t p = 0; p < size_t(kWidth) * kHeight; ++p) {
            EXPECT_NEAR(channels.at("ViewLayer.Combined.G")[p], img.rgb[3 * p + 1],
                        tolerance * std::max(1.0f, img.rgb[3 * p + 1]));
            EXPECT_EQ(channels.at("ViewLayer.Combined.A")[p], 1.0f);
            EXPECT_EQ(channels.at("ViewLayer.IndexOB.X")[p], img.layer("IndexOB")->values[p]);
            EXPECT_EQ(channels.at("ViewLayer.IndexMA.X")[p], img.layer("IndexMA")->values[p]);
            EXPECT_NEAR(channels.at("ViewLayer.Normal.Z")[p], img.layer("Normal")->values[3 * p + 2], tolerance);
            EXPECT_NEAR(channels.at("ViewLayer.Denoising Albedo.B")[p],
                        img.layer("Denoising Albedo")->values[3 * p + 2], tolerance);
        }
        const int x = 2, y = kHeight - 1;  // a pixel of the near plane
        EXPECT_NEAR(channels.at("ViewLayer.Depth.Z")[size_t(y) * kWidth + x], 2.0f, 2.0f * tolerance + 1e-5f);
    }
    std::filesystem::remove(path);
}

// No pass asked: no pass compiled, dispatched or allocated, the memory plan as before,
// the EXR plain RGB, and the same pixels as a render that asks for every pass.
TEST(RenderPasses, ADefaultRenderIsUnchanged) {
    test::gpuContext();
    const Scene scene = twoPlanes();
    const RenderSettings plain = settingsWith({}, 2000), all = settingsWith(kAllPasses, 2000);
    Renderer a(scene, plain), b(scene, all);
    for (int i = 0; i < plain.passes; ++i) {
        a.renderPass();
        b.renderPass();
    }
    const Image ia = a.image(), ib = b.image();
    EXPECT_TRUE(ia.layers.empty());
    EXPECT_EQ(ib.layers.size(), kAllPasses.size());
    EXPECT_EQ(ia.rgb, ib.rgb) << "the passes change no pixel";
    const RenderStats sa = a.stats(), sb = b.stats();
    EXPECT_EQ(sa.stages.count("render: first-hit passes"), 0u);
    EXPECT_EQ(sb.stages.count("render: first-hit passes"), 1u);
    const size_t pixels = size_t(kWidth) * kHeight;
    EXPECT_EQ(sb.gpuBytes - sa.gpuBytes, pixels * sizeof(gpu::GpuFirstHitPixel) + 4 * sizeof(uint32_t));
    EXPECT_EQ(sb.plannedDeviceBytes - sa.plannedDeviceBytes, pixels * device_bytes::kFirstHitPixel +
                                                                  4 * device_bytes::kTriangleNode);
    for (const DeviceMemoryPart& part : planDeviceMemory(SceneCounts{}, plain).parts)
        EXPECT_NE(part.what, "the render passes");
    const std::filesystem::path path = std::filesystem::temp_directory_path() / "pf_render_passes_plain.exr";
    writeExr(path, ia);
    std::set<std::string> names;
    for (const auto& [name, plane] : readChannels(path, nullptr, nullptr)) names.insert(name);
    EXPECT_EQ(names, (std::set<std::string>{"R", "G", "B"}));
    std::filesystem::remove(path);
}

}  // namespace pf
