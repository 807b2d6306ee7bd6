// The glass sphere's caustic in caustic_ring against an independent renderer: Mitsuba
// 3's particle tracer at 64x64 (tests/refs/caustic_ring_ptracer_64x64.exr, NaN where a
// pixel's first hit is a mirror or glass; made by bench/peer/independent_reference.py,
// tests/refs/README.md). A profile through the caustic's peak, along the row and the
// column, must have the reference's peak position, height and width: a radius that is
// too large flattens and widens it; so does the mirror ring's cusp, checked the same way.
// At this size PPPM passes too (its radius is not much wider than a 64x64 pixel here);
// the difference shows at 256x256 (bench/README.md, "256x256").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/camera_selection.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/test_paths.h"

namespace pf {
namespace {

constexpr int kSize = 64;
constexpr int kWindow = 6;   // the peak is searched within this many pixels of the focus
constexpr int kProfile = 12; // profile half-length in pixels

struct Peak {
    int x = 0, y = 0;
    double value = 0;
};

double green(const Image& img, int x, int y) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return std::nan("");
    return img.at(x, y, 1);
}

Peak findPeak(const Image& img, glm::ivec2 around) {
    Peak p;
    p.value = -1;
    for (int y = around.y - kWindow; y <= around.y + kWindow; ++y)
        for (int x = around.x - kWindow; x <= around.x + kWindow; ++x) {
            const double v = green(img, x, y);
            if (std::isfinite(v) && v > p.value) p = {x, y, v};
        }
    return p;
}

// Pixels of the profile through `at` along (dx, dy) at or above half of the peak's
// height over the profile's floor (its smallest value): the full width at half maximum.
int halfMaxWidth(const Image& img, Peak at, int dx, int dy) {
    double floor = at.value;
    for (int t = -kProfile; t <= kProfile; ++t) {
        const double v = green(img, at.x + t * dx, at.y + t * dy);
        if (std::isfinite(v)) floor = std::min(floor, v);
    }
    const double half = floor + 0.5 * (at.value - floor);
    int width = 1;
    for (int sign : {-1, 1})
        for (int t = 1; t <= kProfile; ++t) {
            const double v = green(img, at.x + sign * t * dx, at.y + sign * t * dy);
            if (!(v >= half)) break;
            ++width;
        }
    return width;
}

double windowSum(const Image& img, Peak at, const Image& mask) {
    double sum = 0;
    for (int y = at.y - kWindow; y <= at.y + kWindow; ++y)
        for (int x = at.x - kWindow; x <= at.x + kWindow; ++x) {
            const double m = green(mask, x, y), v = green(img, x, y);
            if (std::isfinite(m) && std::isfinite(v)) sum += v;
        }
    return sum;
}

}  // namespace

TEST(CausticProfile, GlassSphereCausticMatchesTheParticleTracer) {
    test::gpuContext();
    const Image ref = readImage(test::sourceDir() / "tests" / "refs" / "caustic_ring_ptracer_64x64.exr");
    ASSERT_EQ(ref.width, kSize);
    const Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    RenderSettings s;  // defaults (SPPM), at the test's size
    s.width = s.height = kSize;
    s.passes = 24;
    Renderer r(scene, s);
    for (int i = 0; i < s.passes; ++i) r.renderPass();
    const Image img = r.image();

    // Where a light tracer puts the caustic: the line from the light through the
    // sphere's centre meets the floor (tests/gpu/render/photon_render_test.cpp).
    const glm::vec3 light(0.0f, 1.2f, 3.0f), centre(-1.1f, 0.301f, 0.3f);
    const glm::vec3 d = centre - light;
    const glm::vec3 focus = light + d * (light.y / -d.y);
    const Camera cam = selectCamera(scene, -1, 1.0f);
    // focus is in the file's coordinates; the camera in the render frame (Scene::origin).
    const glm::vec4 pc =
        glm::inverse(cam.worldFromCamera) * glm::vec4(glm::vec3(glm::dvec3(focus) - scene.origin), 1.0f);
    const float t = std::tan(0.5f * cam.yfov);
    const glm::ivec2 pf(int((pc.x / (-pc.z * t) + 1) / 2 * kSize), int((1 - pc.y / (-pc.z * t)) / 2 * kSize));

    const Peak want = findPeak(ref, pf), got = findPeak(img, pf);
    ASSERT_GT(want.value, 0.0) << "no caustic in the reference near " << pf.x << "," << pf.y;
    const int wantRow = halfMaxWidth(ref, want, 1, 0), gotRow = halfMaxWidth(img, got, 1, 0);
    const int wantColumn = halfMaxWidth(ref, want, 0, 1), gotColumn = halfMaxWidth(img, got, 0, 1);
    std::printf("caustic peak: reference (%d, %d) %.4f, widths %d x %d; render (%d, %d) %.4f, widths %d x %d\n",
                want.x, want.y, want.value, wantRow, wantColumn, got.x, got.y, got.value, gotRow, gotColumn);
    EXPECT_LE(std::abs(got.x - want.x), 1);
    EXPECT_LE(std::abs(got.y - want.y), 1);
    EXPECT_NEAR(got.value, want.value, 0.2 * want.value);
    EXPECT_LE(std::abs(gotRow - wantRow), std::max(1, wantRow / 4));
    EXPECT_LE(std::abs(gotColumn - wantColumn), std::max(1, wantColumn / 4));
    // The caustic's light around the peak, over the reference's mask.
    const double wantSum = windowSum(ref, want, ref), gotSum = windowSum(img, want, ref);
    EXPECT_NEAR(gotSum, wantSum, 0.08 * wantSum);

    // The cusp of the mirror ring's cardioid, near the image centre: the brightest
    // point of the scene, one or two pixels wide at this size.
    const glm::ivec2 cusp(kSize / 2, kSize * 7 / 16);
    const Peak wantCusp = findPeak(ref, cusp), gotCusp = findPeak(img, cusp);
    std::printf("cusp: reference (%d, %d) %.4f; render (%d, %d) %.4f\n", wantCusp.x, wantCusp.y, wantCusp.value,
                gotCusp.x, gotCusp.y, gotCusp.value);
    EXPECT_LE(std::abs(gotCusp.x - wantCusp.x), 1);
    EXPECT_LE(std::abs(gotCusp.y - wantCusp.y), 1);
    EXPECT_NEAR(gotCusp.value, wantCusp.value, 0.2 * wantCusp.value);
}

}  // namespace pf
