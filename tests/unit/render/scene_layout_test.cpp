// Whether the scene's arrays fit buffer textures and how the image is split into
// storage blocks (render/scene_layout.h, render/image_bands.h) and how compactly the scene is packed
// (render/scene_packing.h, render/octahedral.h). Pure CPU; the GPU side of the split is
// tests/gpu/render/split_render_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "bvh/bvh_builder.h"
#include "common/error.h"
#include "render/device_memory.h"
#include "render/image_bands.h"
#include "render/octahedral.h"
#include "render/scene_layout.h"
#include "render/scene_packing.h"
#include "support/scene_builder.h"

namespace pf {
namespace {

TEST(SceneLayout, AnArrayThatFitsOneBufferTextureIsTaken) {
    // 10 million triangles: 458 MiB of positions, more than the guaranteed 128 MiB
    // storage block, within the 2 GiB buffer texture.
    EXPECT_NO_THROW(checkArrayFitsTexels("the triangle positions", 10'000'000, 48, 1u << 27));
    EXPECT_NO_THROW(checkArrayFitsTexels("the triangle positions", 1u << 24, 16, 1u << 24));  // exactly full
}

TEST(SceneLayout, AnArrayTooBigForABufferTextureIsRefusedNamingTheArrayAndTheNumbers) {
    try {
        checkArrayFitsTexels("the triangle positions", 10'000'000, 48, size_t(1) << 24);
        FAIL() << "no refusal";
    } catch (const SettingsError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("the triangle positions need 458 MiB (10000000 elements)"), std::string::npos) << m;
        EXPECT_NE(m.find("buffer texture (256 MiB)"), std::string::npos) << m;
        EXPECT_EQ(m.find("resolution"), std::string::npos) << m;  // not the image's knob
    }
}

TEST(SceneLayout, TheTexelPoolCountsEightByteTexels) {
    // RG32UI: 2^27 texels hold 1 GiB of texture texels, 128 Mi of them.
    EXPECT_NO_THROW(checkArrayFitsTexels("the textures' texels", size_t(1) << 27, 8, size_t(1) << 27, 8));
    try {
        checkArrayFitsTexels("the textures' texels", (size_t(1) << 27) + 1, 8, size_t(1) << 27, 8);
        FAIL() << "no refusal";
    } catch (const SettingsError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("the textures' texels need 1024 MiB (134217729 elements)"), std::string::npos) << m;
        EXPECT_NE(m.find("buffer texture (1024 MiB)"), std::string::npos) << m;
    }
}

TEST(ImageBands, AnImageThatFitsIsOneBandAndKeepsItsWave) {
    const ImageSplit s = splitImage(640 * 480, 1u << 20, 64, 12, size_t(128) << 20, 16);
    EXPECT_EQ(s.bands.count(), 1u);
    EXPECT_EQ(s.wave, 1u << 20);
}

TEST(ImageBands, A4kImageOnTheGuaranteedBlockIsBandedInWholeAlignedWaves) {
    const uint32_t pixels = 4096 * 4096;
    const ImageSplit s = splitImage(pixels, 1u << 20, 64, 12, size_t(128) << 20, 256);
    EXPECT_EQ(s.bands.count(), 2u);  // 192 MiB of sums in blocks of 128 MiB
    uint32_t covered = 0;
    for (uint32_t b = 0; b < s.bands.count(); ++b) {
        EXPECT_EQ(s.bands.first(b), covered);
        EXPECT_LE(size_t(s.bands.size(b)) * 12, size_t(128) << 20);
        EXPECT_EQ(size_t(s.bands.first(b)) * 12 % 256, 0u);
        if (b + 1 < s.bands.count()) {
            EXPECT_EQ(s.bands.size(b) % s.wave, 0u);
        }
        covered += s.bands.size(b);
    }
    EXPECT_EQ(covered, pixels);
}

TEST(ImageBands, TheWaveShrinksUntilItsBuffersFitABlock) {
    const ImageSplit s = splitImage(100, 1u << 20, 64, 12, 4096, 16);
    EXPECT_EQ(s.wave, 64u);  // 4096 / 64 bytes a path
    EXPECT_EQ(s.bands.count(), 1u);
}

TEST(Octahedral, EveryDirectionRoundTripsWithinTwoTenthsOfAMilliradian) {
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        // A Fibonacci sphere, and the axes and their neighbours.
        const double z = 1 - (i + 0.5) / 10000.0;
        const double r = std::sqrt(std::max(0.0, 1 - z * z)), phi = i * 2.399963229728653;
        const glm::vec3 n = glm::normalize(glm::vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
        const glm::dvec3 d(octahedralDecode(octahedralEncode(n))), e(n);
        // The angle from the cross product, in double: acos of a float dot near 1 would
        // measure float's rounding (3e-4 rad an ulp), not the encoding.
        worst = std::max(worst, std::atan2(glm::length(glm::cross(d, e)), glm::dot(d, e)));
    }
    for (glm::vec3 n : {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, -1), glm::vec3(0, 0, 1)}) {
        const glm::vec3 d = octahedralDecode(octahedralEncode(n));
        EXPECT_GT(glm::dot(d, n), 0.9999999f);
    }
    EXPECT_LT(worst, 2e-4);  // measured 1.24e-4 rad (0.007 degrees) on these 20000
    EXPECT_EQ(octahedralDecode(octahedralEncode(glm::vec3(0))), glm::vec3(0, 0, 1));
}

TEST(ScenePacking, CornersWithTheSameNormalAndUvShareOneVertex) {
    // A flat quad grid: every corner has the same normal and uv, so one vertex serves all.
    test::SceneBuilder b;
    const uint32_t m = b.material(test::diffuse(0.5f));
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x)
            b.quad({x, y, 0}, {x + 1, y, 0}, {x + 1, y + 1, 0}, {x, y + 1, 0}, m);
    const Scene scene = b.build();
    const Bvh bvh = buildBvh(scene.positions);
    const PackedScene p = packScene(scene, bvh);
    ASSERT_EQ(p.shading.size(), 200u);
    EXPECT_EQ(p.vertices.size(), 1u);
    for (size_t slot = 0; slot < p.shading.size(); ++slot) {
        EXPECT_EQ(p.shading[slot].meta.w, m);
        const glm::vec3 n = octahedralDecode(p.vertices[p.shading[slot].meta.x].normal);
        EXPECT_GT(n.z, 0.99999f);
    }
    // 48 (positions) + 16 (corner indices) + nodes + one vertex shared by all.
    const double bytes = deviceBytesPerTriangle(p);
    EXPECT_GT(bytes, 64.0);
    EXPECT_LT(bytes, 96.0);
    EXPECT_NEAR(bytes, 64.0 + (16.0 + 64.0 * p.nodes.size()) / 200.0, 1e-9);
}

// A material whose textures read a second uv set: each corner indexes a pair of records,
// the second's uv that set's; equal pairs merge, and a one-set material's corners next
// to it stay single records.
TEST(ScenePacking, ASecondUvSetIsTheNextRecordOfEachCorner) {
    test::SceneBuilder b;
    Material two = test::diffuse(0.5f);
    two.baseColorTexture = 0;
    two.emissiveTexture = 1;
    two.emission = glm::vec3(1.0f);
    Material one = test::diffuse(0.5f);
    one.baseColorTexture = 0;
    const uint32_t m2 = b.material(two), m1 = b.material(one);
    b.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, m2);
    b.quad({2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {2, 1, 0}, m1);
    Scene scene = b.build();
    scene.textures.resize(2);
    for (Texture& t : scene.textures) t.width = t.height = 1, t.rgba = {1, 1, 1, 1};
    scene.textures[1].secondUvSet = true;
    scene.uvs1.assign(scene.uvs.size(), glm::vec2(0.0f));
    for (size_t v = 0; v < 6; ++v) scene.uvs1[v] = glm::vec2(scene.positions[v].y, 7.0f);  // (0 or 1, 7)
    const Bvh bvh = buildBvh(scene.positions);
    const PackedScene p = packScene(scene, bvh);
    EXPECT_TRUE(p.features.secondUvSet);
    EXPECT_NE(p.materials[m2].meta.y & MATERIAL_FLAG_SECOND_UV_SET, 0u);
    EXPECT_EQ(p.materials[m1].meta.y & MATERIAL_FLAG_SECOND_UV_SET, 0u);
    EXPECT_NE(p.textures[1].info.w & TEXTURE_SECOND_UV_SET, 0u);
    EXPECT_EQ(p.textures[0].info.w & TEXTURE_SECOND_UV_SET, 0u);
    // Two distinct pairs (uv1.x 0 or 1, normal and uv the same) and one single record.
    EXPECT_EQ(p.vertices.size(), 5u);
    for (size_t slot = 0; slot < p.shading.size(); ++slot) {
        const glm::uvec4 c = p.shading[slot].meta;
        if (SHADING_MATERIAL(c) != m2) continue;
        const size_t t = bvh.triangleOrder[slot];
        for (int v = 0; v < 3; ++v) {
            ASSERT_LT(c[v] + 1, p.vertices.size());
            EXPECT_EQ(p.vertices[c[v] + 1].uv, scene.uvs1[3 * t + size_t(v)]) << "slot " << slot << " corner " << v;
            EXPECT_EQ(p.vertices[c[v]].uv, scene.uvs[3 * t + size_t(v)]);
        }
    }
}

// A texture that shares another's texels (Texture::texelsOf) points at them: the
// device holds one copy.
TEST(ScenePacking, TexturesThatShareTexelsPointAtOneCopy) {
    test::SceneBuilder b;
    Material m = test::diffuse(0.5f);
    m.baseColorTexture = 1;
    b.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, b.material(m));
    Scene scene = b.build();
    scene.textures.resize(3);
    for (Texture& t : scene.textures) t.width = 2, t.height = 1, t.rgba = {1, 1, 1, 1, 0, 0, 0, 1};
    scene.textures[0].rgba = {0.5f, 0.5f, 0.5f, 1, 0.5f, 0.5f, 0.5f, 1};  // its own image
    scene.textures[2].texelsOf = 1;
    scene.textures[2].uvTransform = glm::mat3(2.0f);
    const PackedScene p = packScene(scene, buildBvh(scene.positions));
    ASSERT_EQ(p.textures.size(), 3u);
    EXPECT_EQ(p.texels.size(), 4u);  // textures 0 and 1, two texels each
    EXPECT_EQ(p.textures[1].info.x, 2u);
    EXPECT_EQ(p.textures[2].info.x, p.textures[1].info.x);
    EXPECT_EQ(p.textures[2].uvRow0.x, 2.0f);
}

TEST(DeviceMemory, ARenderTooBigForTheBudgetIsRefusedNamingTheLargestPartAndItsKnob) {
    RenderSettings s;
    s.width = 4096;
    s.height = 4096;
    s.photons = 100000;
    const DeviceMemoryPlan plan = planDeviceMemory(sceneCountsFromTriangles(2'000'000, 0, false, true), s);
    // 2e6 triangles: 64 bytes each, 1.5 vertices of 16 and half a node of 64 a triangle.
    EXPECT_EQ(plan.parts[0].bytes, size_t(2'000'000) * (64 + 24 + 32) + 64);
    EXPECT_NO_THROW(checkDeviceMemory(plan, plan.total(), "allowed"));
    EXPECT_NO_THROW(checkDeviceMemory(plan, 0, "unknown"));
    try {
        checkDeviceMemory(plan, size_t(512) << 20, "allowed by the test");
        FAIL() << "no refusal";
    } catch (const SettingsError& e) {
        const std::string m = e.what();
        // The image buffers (640 MiB at 4096^2) are the largest part, then the eye
        // wavefront's 2^20 paths of 368 bytes.
        EXPECT_NE(m.find("the image buffers 640 MiB (a smaller --width/--height)"), std::string::npos) << m;
        EXPECT_NE(m.find("the eye wavefront 368 MiB (none: at most 2^20 paths a wave)"), std::string::npos) << m;
        EXPECT_EQ(m.find("the scene's triangles and BVH"), std::string::npos) << m;  // 229 MiB, third
        EXPECT_NE(m.find("more than the 512 MiB allowed by the test"), std::string::npos) << m;
    }
}

// The wavefront's knob is the one that shrinks it: the image below 2^20 pixels, the
// gather rays where there are any, none for a full wave without them.
TEST(DeviceMemory, TheEyeWavefrontNamesTheSettingThatShrinksIt) {
    auto knobOf = [](const RenderSettings& s) {
        for (const DeviceMemoryPart& p : planDeviceMemory(sceneCountsFromTriangles(100, 0, false, true), s).parts)
            if (p.what == "the eye wavefront") return p.knob;
        return std::string("no wavefront part");
    };
    RenderSettings s;
    s.width = 640;
    s.height = 480;
    EXPECT_EQ(knobOf(s), "a smaller --width/--height");
    s.finalGather = 4;
    EXPECT_EQ(knobOf(s), "fewer --final-gather rays");
    s.finalGather = 0;
    s.width = s.height = 2048;
    EXPECT_EQ(knobOf(s), "none: at most 2^20 paths a wave");
}

// Each map's buffer stores at most kMaxStoredPhotons (photon_tracer.cpp allocates
// within it), so the plan of a huge photon count is that cap, not 5 photons an emitted
// one: below it the plan grows with the photons, above it not at all.
TEST(DeviceMemory, ThePhotonMapsStopGrowingAtTheStoredPhotonCap) {
    auto photonBytes = [](int photons) {
        RenderSettings s;
        s.photons = photons;
        for (const DeviceMemoryPart& p : planDeviceMemory(sceneCountsFromTriangles(100, 0, false, true), s).parts)
            if (p.what == "the photon maps") return p.bytes;
        return size_t(0);
    };
    using device_bytes::kMaxStoredPhotons;
    using device_bytes::kPhoton;
    EXPECT_EQ(photonBytes(1'000'000), size_t(2) * 5 * 1'000'000 * kPhoton);
    // Above 2^22 emitted the global map is full; above 2^24 the caustic one too.
    EXPECT_EQ(photonBytes(8'000'000), size_t(2) * (8'000'000 + kMaxStoredPhotons) * kPhoton);
    EXPECT_EQ(photonBytes(40'000'000), size_t(2) * 2 * kMaxStoredPhotons * kPhoton);
    EXPECT_EQ(photonBytes(100'000'000), photonBytes(40'000'000));
}

}  // namespace
// Camera connections cost a light vertex per caustic photon and a splat a pixel: planned
// where SPPM may estimate the caustics, not with cameraConnections = off.
TEST(DeviceMemory, CameraConnectionsArePlannedWhereTheyMayRun) {
    auto connectionBytes = [](bool sppm, CameraConnectionsMode setting) {
        RenderSettings s;
        s.width = 1000;
        s.height = 1000;
        s.photons = 1'000'000;
        s.cameraConnections = setting;
        for (const DeviceMemoryPart& p : planDeviceMemory(sceneCountsFromTriangles(100, 0, sppm, true), s).parts)
            if (p.what == "the camera connections") return p.bytes;
        return size_t(0);
    };
    EXPECT_EQ(connectionBytes(true, CameraConnectionsMode::kAuto),
              size_t(1'000'000) * device_bytes::kLightVertex + size_t(1'000'000) * device_bytes::kCameraSplat);
    EXPECT_EQ(connectionBytes(true, CameraConnectionsMode::kOff), 0u);
    EXPECT_EQ(connectionBytes(false, CameraConnectionsMode::kAuto), 0u);
}

// The render passes are planned only when asked: 80 bytes a pixel, and each triangle's
// node (4 bytes) for objectIndex; a request too big for the budget names them and their knob.
TEST(DeviceMemory, RenderPassesArePlannedOnlyWhenAsked) {
    auto passBytes = [](std::vector<RenderPass> passes) {
        RenderSettings s;
        s.width = 1000;
        s.height = 1000;
        s.renderPasses = std::move(passes);
        for (const DeviceMemoryPart& p : planDeviceMemory(sceneCountsFromTriangles(100, 0, false, true), s).parts)
            if (p.what == "the render passes") return p.bytes;
        return size_t(0);
    };
    EXPECT_EQ(passBytes({}), 0u);
    EXPECT_EQ(passBytes({RenderPass::kDepth}), size_t(1'000'000) * device_bytes::kFirstHitPixel);
    EXPECT_EQ(passBytes({RenderPass::kDepth, RenderPass::kObjectIndex}),
              size_t(1'000'000) * device_bytes::kFirstHitPixel + 100 * device_bytes::kTriangleNode);
    RenderSettings s;
    s.width = s.height = 16384;
    s.photons = 0;
    s.renderPasses = {RenderPass::kNormal};
    try {
        checkDeviceMemory(planDeviceMemory(sceneCountsFromTriangles(100, 0, false, false), s), size_t(8) << 30,
                          "allowed by the test");
        FAIL() << "no refusal";
    } catch (const SettingsError& e) {
        const std::string m = e.what();  // 20 GiB of passes at 16384^2, the image buffers' 10 GiB next
        EXPECT_NE(m.find("the render passes 20480 MiB (fewer --render-passes or a smaller image)"), std::string::npos)
            << m;
    }
}

}  // namespace pf
