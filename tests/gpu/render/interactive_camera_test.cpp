// Issue 15: a camera change restarts only the eye accumulation (Renderer::setCamera).
// A moved render converges to a fresh render at the new camera, within the noise two
// seeds differ by; the move traces no photon (the first pass after it estimates from
// the maps on the GPU) and the photon passes carry on where they were; SPPM's
// per-pixel statistics start again; the pick ray finds what a brute-force search does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "bvh/ray_triangle_reference.h"
#include "render/renderer.h"
#include "render/settings_pose.h"
#include "scene/camera_selection.h"
#include "common/error.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/test_paths.h"

namespace pf {
namespace {

RenderSettings small(const std::string& estimator) {
    RenderSettings s;
    s.width = 40;
    s.height = 30;
    s.passes = 12;
    s.photons = 4000;
    s.estimator = settingNamed<Estimator>(estimator);
    return s;
}

// The scene's own camera turned 12 degrees about the vertical through the box's centre
// and pulled back a little: the view a user reaches with one drag. File coordinates.
std::array<double, 16> movedCamera(const Scene& scene) {
    const Camera c = selectCamera(scene, -1, 4.0f / 3.0f);
    const glm::dvec3 center = glm::dvec3(scene.bounds.center()) + scene.origin;
    glm::dmat4 m(c.worldFromCamera);
    m[3] = glm::dvec4(scene.inFile(glm::vec3(c.worldFromCamera[3])), 1.0);
    const double a = 12.0 * 3.14159265358979 / 180.0;
    glm::dmat4 turn(1.0);
    turn[0] = glm::dvec4(std::cos(a), 0, -std::sin(a), 0);
    turn[2] = glm::dvec4(std::sin(a), 0, std::cos(a), 0);
    glm::dmat4 toCenter(1.0), back(1.0);
    toCenter[3] = glm::dvec4(-center, 1.0);
    back[3] = glm::dvec4(center, 1.0);
    m = back * turn * toCenter * m;
    m[3] += 0.05 * m[2];  // along the camera's +z: back
    std::array<double, 16> out{};
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) out[size_t(4 * col + row)] = m[col][row];
    return out;
}

// Mean absolute difference of 4x4 block means over the reference's mean: the photon
// maps' low-frequency noise stays in it, per-pixel eye noise mostly averages out.
double blockDifference(const Image& a, const Image& b) {
    double diff = 0, sum = 0;
    for (int by = 0; by + 4 <= a.height; by += 4)
        for (int bx = 0; bx + 4 <= a.width; bx += 4)
            for (int c = 0; c < 3; ++c) {
                double ma = 0, mb = 0;
                for (int y = by; y < by + 4; ++y)
                    for (int x = bx; x < bx + 4; ++x) {
                        ma += a.rgb[size_t(3 * (y * a.width + x) + c)];
                        mb += b.rgb[size_t(3 * (y * b.width + x) + c)];
                    }
                diff += std::abs(ma - mb);
                sum += mb;
            }
    return diff / std::max(sum, 1e-12);
}

Image render(Renderer& r, int passes) {
    for (int i = 0; i < passes; ++i) r.renderPass();
    EXPECT_EQ(r.stats().nonFiniteSamples, 0u);
    return r.image();
}

// A fresh render at `transform`: its own load, re-centred at that camera as a batch
// frame's would be.
Image freshRender(RenderSettings s, const std::array<double, 16>& transform, uint32_t seed) {
    s.cameraTransform = transform;
    s.seed = seed;
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s));
    Renderer r(scene, s);
    return render(r, s.passes);
}

class CameraMove : public ::testing::TestWithParam<const char*> {};

TEST_P(CameraMove, ConvergesToAFreshRenderAtTheNewCamera) {
    test::gpuContext();
    const RenderSettings s = small(GetParam());
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s));
    const std::array<double, 16> moved = movedCamera(scene);

    Renderer r(scene, s);
    const Image before = render(r, 4);
    r.setCamera(selectCamera(scene, s.camera, 4.0f / 3.0f, moved));
    EXPECT_EQ(r.passes(), 0);
    const Image after = render(r, s.passes);

    const Image fresh = freshRender(s, moved, 1), otherSeed = freshRender(s, moved, 2);
    const double noise = blockDifference(otherSeed, fresh);
    const double moveError = blockDifference(after, fresh);
    const double unmoved = blockDifference(before, fresh);
    std::printf("%s: moved vs fresh %.4f, two seeds %.4f, the unmoved view %.4f\n", GetParam(), moveError, noise,
                unmoved);
    // The same seed: the eye paths are the fresh render's, the photon maps other passes'.
    EXPECT_LT(moveError, noise) << "noise between seeds " << noise;
    // The test can fail: the view before the move is far from the moved one.
    EXPECT_GT(unmoved, 2.0 * noise) << "noise between seeds " << noise;
}

// Moved away and back, the render converges to a plain render of the first view.
TEST_P(CameraMove, MovedAndMovedBackConvergesToAPlainRender) {
    test::gpuContext();
    const RenderSettings s = small(GetParam());
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s));
    Renderer r(scene, s);
    render(r, 3);
    r.setCamera(selectCamera(scene, s.camera, 4.0f / 3.0f, movedCamera(scene)));
    render(r, 2);
    r.setCamera(selectCamera(scene, s.camera, 4.0f / 3.0f));
    const Image back = render(r, s.passes);

    Renderer plain(scene, s), other(scene, [&] { RenderSettings o = s; o.seed = 2; return o; }());
    const Image reference = render(plain, s.passes), otherSeed = render(other, s.passes);
    const double noise = blockDifference(otherSeed, reference);
    const double backError = blockDifference(back, reference);
    std::printf("%s: moved back vs plain %.4f, two seeds %.4f\n", GetParam(), backError, noise);
    EXPECT_LT(backError, noise) << "noise between seeds " << noise;
}

INSTANTIATE_TEST_SUITE_P(Estimators, CameraMove, ::testing::Values("progressive", "sppm", "auto"));

// The photon statistics of a camera-only change: the first pass after it emits no
// photon, and the passes after it trace exactly one pass's photons each, continuing
// the photon pass count (and PPPM's shrinking radius) instead of starting over.
TEST(CameraMove, TracesNoPhotonsForACameraChange) {
    test::gpuContext();
    RenderSettings s = small("progressive");
    s.eyeSamplesPerMap = 1;  // a map a pass, so that the counts below are the passes'
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s));
    Renderer r(scene, s);
    for (int i = 0; i < 3; ++i) r.renderPass();
    const RenderStats before = r.stats();
    ASSERT_EQ(r.photonPasses(), 3);
    ASSERT_EQ(before.photonsEmitted, 3u * uint64_t(s.photons));
    const float radiusBefore = before.lastPhotonPass.globalRadius;

    r.setCamera(selectCamera(scene, s.camera, 4.0f / 3.0f, movedCamera(scene)));
    r.renderPass();
    const RenderStats first = r.stats();
    EXPECT_EQ(first.photonsEmitted, before.photonsEmitted) << "the move re-traced photons";
    EXPECT_EQ(r.photonPasses(), 3);
    EXPECT_EQ(r.passes(), 1);
    EXPECT_GT(first.eyeRays, before.eyeRays);

    r.renderPass();
    const RenderStats second = r.stats();
    EXPECT_EQ(second.photonsEmitted, 4u * uint64_t(s.photons));
    EXPECT_EQ(r.photonPasses(), 4);
    EXPECT_EQ(r.passes(), 2);
    EXPECT_LT(second.lastPhotonPass.globalRadius, radiusBefore) << "the radius schedule started over";
}

// A pass interrupted by a newer camera counts nothing and leaves the maps as they were:
// after the move the next pass is the pass an uninterrupted move gives (same map, same
// random numbers), and nothing renders until the camera is set.
TEST(CameraMove, AnInterruptedPassCountsNothingAndTheMoveRendersAsWithout) {
    test::gpuContext();
    const RenderSettings s = small("progressive");
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s));
    const Camera moved = selectCamera(scene, s.camera, 4.0f / 3.0f, movedCamera(scene));
    Renderer r(scene, s);
    render(r, 2);
    int asked = 0;
    EXPECT_TRUE(r.renderPassUnless([&] { ++asked; return false; }, 4));
    EXPECT_EQ(asked, 3) << "between the four parts";
    EXPECT_EQ(r.passes(), 3);
    const uint64_t photons = r.stats().photonsEmitted;
    r.setCamera(moved);
    EXPECT_FALSE(r.renderPassUnless([] { return true; }, 4));
    EXPECT_EQ(r.passes(), 0);
    EXPECT_THROW(r.renderPass(), SettingsError);
    r.setCamera(moved);
    const Image afterInterrupt = render(r, 1);
    r.setCamera(moved);
    const Image uninterrupted = render(r, 1);
    EXPECT_EQ(afterInterrupt.rgb, uninterrupted.rgb);
    EXPECT_EQ(r.stats().photonsEmitted, photons) << "the interrupted pass and the moves traced no photon";
}

// SPPM's statistics belong to the points the pixels saw: a move clears them.
TEST(CameraMove, ResetsSppmStatistics) {
    test::gpuContext();
    const RenderSettings s = small("sppm");
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s));
    Renderer r(scene, s);
    for (int i = 0; i < 2; ++i) r.renderPass();
    ASSERT_TRUE(r.photonMaps() && r.photonMaps()->sppm());
    auto seeded = [&] {
        size_t n = 0;
        const std::vector<float> f = r.photonMaps()->downloadSppm();
        for (size_t i = 3; i < f.size(); i += sizeof(gpu::GpuSppmPixel) / sizeof(float)) n += f[i] > 0;  // tau.w = R
        return n;
    };
    ASSERT_GT(seeded(), 0u);
    r.setCamera(selectCamera(scene, s.camera, 4.0f / 3.0f, movedCamera(scene)));
    EXPECT_EQ(seeded(), 0u);
    EXPECT_EQ(r.checkpoint().evenSum, std::vector<float>(size_t(s.width) * s.height * 3, 0.0f));
}

// The coarse first frame: at factor 1 it is exactly the first pass after the move
// (same maps, same random numbers); at factor 4 every 4x4 block is one sample, about as
// bright as the full image; it traces no photon and leaves the accumulation untouched.
TEST(CameraMove, PreviewIsACoarseFirstPassOutsideTheAccumulation) {
    test::gpuContext();
    for (const char* estimator : {"progressive", "sppm"}) {
        SCOPED_TRACE(estimator);
        const RenderSettings s = small(estimator);
        const Scene scene = loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s));
        const Camera moved = selectCamera(scene, s.camera, 4.0f / 3.0f, movedCamera(scene));
        Renderer a(scene, s);
        EXPECT_THROW(a.preview(4), SettingsError);  // no maps yet
        render(a, 2);
        a.setCamera(moved);
        const uint64_t photons = a.stats().photonsEmitted;
        const Image exact = a.preview(1);
        const Image coarse = a.preview(4);
        EXPECT_EQ(a.stats().photonsEmitted, photons);
        EXPECT_EQ(a.passes(), 0);
        const Image first = render(a, 1);
        // The same move again without previews: the same maps serve it (none was built
        // since), the same random numbers. (Two renderers would differ in the order
        // their photons were stored, which the GPU's atomics leave open.)
        a.setCamera(moved);
        const Image without = render(a, 1);
        EXPECT_EQ(a.stats().photonsEmitted, photons);
        EXPECT_EQ(exact.rgb, first.rgb) << "factor 1 is the first pass itself";
        EXPECT_EQ(first.rgb, without.rgb) << "the previews left the accumulation as it was";
        double sumCoarse = 0, sumFirst = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x)
                for (int c = 0; c < 3; ++c) {
                    const size_t i = size_t(3 * (y * s.width + x) + c);
                    const size_t corner = size_t(3 * ((y / 4 * 4) * s.width + x / 4 * 4) + c);
                    EXPECT_EQ(coarse.rgb[i], coarse.rgb[corner]);
                    // Clamped as a display clamps: 70 coarse samples may miss the small
                    // emitter whose few pixels dominate an unclamped mean.
                    sumCoarse += std::min(coarse.rgb[i], 1.0f);
                    sumFirst += std::min(first.rgb[i], 1.0f);
                }
        EXPECT_NEAR(sumCoarse / sumFirst, 1.0, 0.25);
    }
}

// The pick ray hits what a brute-force search over every triangle hits, at the pixel's
// centre; a pixel outside the image picks nothing.
TEST(CameraMove, PickFindsTheSurfaceUnderThePixel) {
    test::gpuContext();
    const RenderSettings s = small("progressive");
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"), loadOptionsFor(s));
    Renderer r(scene, s);
    const Camera& c = r.camera();
    int hits = 0, misses = 0;
    // The middle sees the box; the corners see past it, into nothing.
    for (auto [x, y] : {std::pair{20.0, 15.0}, std::pair{14.25, 11.5}, std::pair{27.0, 19.75}, std::pair{0.5, 29.5},
                        std::pair{39.5, 0.5}}) {
        SCOPED_TRACE(std::to_string(x) + ", " + std::to_string(y));
        const auto hit = r.pick(x, y);
        const float tanHalf = std::tan(0.5f * c.yfov);
        const glm::vec3 dc = glm::normalize(glm::vec3(float(2 * x / s.width - 1) * tanHalf * 4.0f / 3.0f,
                                                      float(1 - 2 * y / s.height) * tanHalf, -1.0f));
        const glm::vec3 o(c.worldFromCamera[3]), d = glm::normalize(glm::vec3(c.worldFromCamera * glm::vec4(dc, 0)));
        float best = 1e30f;  // the GPU's "no limit"
        const RayShear shear = makeRayShear(o, d);
        for (size_t t = 0; t + 2 < scene.positions.size(); t += 3) {
            TriangleHit h;
            if (intersectTriangle(shear, scene.positions[t], scene.positions[t + 1], scene.positions[t + 2], 0.0f,
                                  best, h))
                best = h.t;
        }
        ASSERT_EQ(hit.has_value(), best < 1e30f);
        if (!hit) {
            ++misses;
            continue;
        }
        EXPECT_NEAR(glm::length(*hit - o), best, 1e-4f * best);
        EXPECT_NEAR(glm::dot(glm::normalize(*hit - o), d), 1.0f, 1e-5f) << "on the pixel's ray";
        ++hits;
    }
    EXPECT_EQ(hits, 3);
    EXPECT_EQ(misses, 2);
    EXPECT_FALSE(r.pick(-1, 3).has_value());
    EXPECT_FALSE(r.pick(3, s.height).has_value());
}

}  // namespace
}  // namespace pf
