// Numerically hard scenes (issue 3, "Hard cases"): each renders with photon maps and
// gives finite, non-negative pixels without hanging — or, for scale, the same image.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/render_image.h"
#include "support/scene_builder.h"
#include "support/test_paths.h"

namespace pf {
namespace {

using test::diffuse;

RenderSettings photonSettings(int photons = 20000) {
    RenderSettings s;
    s.width = 24;
    s.height = 18;
    s.passes = 2;
    s.photons = photons;
    return s;
}

struct Result {
    Image image;
    RenderStats stats;
};

Result render(const Scene& scene, const RenderSettings& s) {
    test::gpuContext();
    Renderer r(scene, s);
    for (int i = 0; i < s.passes; ++i) r.renderPass();
    return {r.image(), r.stats()};
}

void expectFinite(const Result& r) {
    EXPECT_EQ(r.stats.nonFiniteSamples, 0u);
    size_t bad = 0;
    for (float v : r.image.rgb) bad += !(std::isfinite(v) && v >= 0.0f);
    EXPECT_EQ(bad, 0u);
}

}  // namespace

TEST(HardCases, LightInsideClosedGeometryStaysInside) {
    test::SceneBuilder b;
    uint32_t white = b.material(diffuse(0.7f));
    b.box(glm::vec3(-1), glm::vec3(1), white, test::SceneBuilder::Facing::kInward);
    PunctualLight l;
    l.intensity = glm::vec3(5);
    b.light(l);
    b.camera({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.6f);  // outside the box
    Scene outside = b.build();
    Scene inside = outside;
    inside.cameras[0].worldFromCamera[3] = glm::vec4(0, 0, 0.9f, 1);
    Result out = render(outside, photonSettings());
    Result in = render(inside, photonSettings());
    expectFinite(out);
    expectFinite(in);
    EXPECT_GT(out.stats.photonsStored, 0u);  // photons bounce around inside
    // Direct light cannot get out (shadow rays), nor can photons; what a density
    // estimate leaks is the known edge effect: a query on the outside of one wall
    // within the radius of an edge sees photons on the inside of the next wall.
    EXPECT_LT(test::meanOf(out.image), 0.05 * test::meanOf(in.image))
        << test::meanOf(out.image) << " vs " << test::meanOf(in.image);
}

// A closed room of zero-thickness walls, its floor continued outside by the ground, lit
// from outside: no light reaches the inside, so every pixel seen from inside is black.
// A density estimate on the floor by a wall used to gather the photons on the wall's
// sunlit outside and on the ground beyond it (the same plane as the floor): the light
// through thin walls and the bright line along inner corners. The walls beside each
// query (lib/gather_walls.glsl) leave them out.
TEST(HardCases, LightOutsideAClosedRoomDoesNotLeakIn) {
    test::SceneBuilder b;
    uint32_t white = b.material(diffuse(0.7f));
    b.box(glm::vec3(-1, 0, -1), glm::vec3(1, 2, 1), white, test::SceneBuilder::Facing::kInward);
    // The ground around the room, in the floor's plane, facing up.
    b.quad({-4, 0, 1}, {-4, 0, 4}, {4, 0, 4}, {4, 0, 1}, white);
    b.quad({-4, 0, -4}, {-4, 0, -1}, {4, 0, -1}, {4, 0, -4}, white);
    b.quad({-4, 0, -1}, {-4, 0, 1}, {-1, 0, 1}, {-1, 0, -1}, white);
    b.quad({1, 0, -1}, {1, 0, 1}, {4, 0, 1}, {4, 0, -1}, white);
    PunctualLight l;
    l.position = {0.5f, 4, 3};  // above the ground in front of the wall z = 1
    l.intensity = glm::vec3(40);
    b.light(l);
    b.camera({0.3f, 1.0f, -0.6f}, {0.6f, 0.1f, 1}, {0, 1, 0}, 1.2f);  // inside, toward z = 1's foot
    Result r = render(b.build(), photonSettings(40000));
    expectFinite(r);
    EXPECT_GT(r.stats.photonsStored, 500u);
    size_t lit = 0;
    std::ostringstream where;
    for (size_t i = 0; i < r.image.rgb.size(); ++i)
        if (r.image.rgb[i] > 0.0f && lit++ < 8)
            where << " (" << i / 3 % r.image.width << ", " << i / 3 / r.image.width << ") " << r.image.rgb[i];
    EXPECT_EQ(lit, 0u) << "mean " << test::meanOf(r.image) << "; lit:" << where.str();
}

// The Cornell box's light hangs just under the ceiling. The ceiling above it gets
// almost no light; seen through the gap along the panel's far edge it is a dark strip
// in Mitsuba's path-traced reference (bench/references/256/cornell_box.exr, 4096 spp).
// A density estimate there used to gather the lit ceiling beyond the panel's edge
// (11x the reference at 8 passes); the gather radius now stops under the panel
// (lib/gather_radius.glsl), and the strip is as dark as the reference. Its 44 dim
// pixels are noisy: at 8 passes seeds 1-3 gave 0.49x-1.45x of the reference, at 16
// passes seeds 1-4 0.72x-1.27x, hence 16 passes.
TEST(HardCases, TheCeilingAboveTheCornellBoxLightIsAsDarkAsMitsubas) {
    test::gpuContext();
    const Image ref = readImage(test::sourceDir() / "bench" / "references" / "256" / "cornell_box.exr");
    ASSERT_EQ(ref.width, 256);
    RenderSettings s;  // defaults, at the reference's size
    s.width = s.height = 256;
    s.passes = 16;
    const Result r = render(loadScene(test::scenePath("cornell_box.gltf")), s);
    expectFinite(r);
    // The strip: the rows just above the panel, where the reference is below 0.03.
    double want = 0, got = 0;
    int pixels = 0;
    auto grey = [](const Image& im, int x, int y) {
        return (double(im.at(x, y, 0)) + im.at(x, y, 1) + im.at(x, y, 2)) / 3;
    };
    for (int y = 25; y < 36; ++y)
        for (int x = 95; x < 150; ++x)
            if (grey(ref, x, y) < 0.03) {
                want += grey(ref, x, y);
                got += grey(r.image, x, y);
                ++pixels;
            }
    ASSERT_GE(pixels, 30);
    EXPECT_NEAR(got / want, 1.0, 0.5) << pixels << " strip pixels: render " << got / pixels << ", reference "
                                      << want / pixels;
}

TEST(HardCases, AreaLightTouchingAWall) {
    test::SceneBuilder b;
    uint32_t white = b.material(diffuse(0.7f));
    Material e;
    e.baseColor = glm::vec3(0);
    e.emission = glm::vec3(5);
    uint32_t light = b.material(e);
    b.quad({-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, white);   // floor, up
    b.quad({-2, 0, -2}, {2, 0, -2}, {2, 2, -2}, {-2, 2, -2}, white);  // back wall
    // The light shares its edge with the wall at z = -2 and faces down.
    b.quad({-0.5f, 1.5f, -2}, {0.5f, 1.5f, -2}, {0.5f, 1.5f, -1}, {-0.5f, 1.5f, -1}, light);
    b.camera({0, 1, 4}, {0, 0.8f, 0}, {0, 1, 0}, 0.8f);
    Result r = render(b.build(), photonSettings());
    expectFinite(r);
    EXPECT_GT(test::meanOf(r.image), 0.0);
}

TEST(HardCases, GrazingDirectionalLight) {
    test::SceneBuilder b;
    uint32_t white = b.material(diffuse(0.8f));
    b.quad({-5, 0, -5}, {-5, 0, 5}, {5, 0, 5}, {5, 0, -5}, white);
    b.quad({-1, 0, -1}, {1, 0, -1}, {1, 1, -1}, {-1, 1, -1}, white);
    PunctualLight l;
    l.type = PunctualLight::Type::kDirectional;
    l.direction = glm::normalize(glm::vec3(1, -1e-4f, 0));  // almost parallel to the floor
    l.intensity = glm::vec3(3);
    b.light(l);
    b.camera({0, 3, 6}, {0, 0, 0}, {0, 1, 0}, 0.8f);
    expectFinite(render(b.build(), photonSettings()));
}

TEST(HardCases, NoPhotonStoredGivesAFiniteImage) {
    test::SceneBuilder b;
    uint32_t white = b.material(diffuse(0.8f));
    b.quad({-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);
    PunctualLight l;  // a spot pointing away from the only surface
    l.type = PunctualLight::Type::kSpot;
    l.position = {0, 1, 0};
    l.direction = {0, 1, 0};
    l.outerConeAngle = 0.3f;
    l.intensity = glm::vec3(10);
    b.light(l);
    b.camera({0, 2, 3}, {0, 0, 0}, {0, 1, 0}, 0.8f);
    Result r = render(b.build(), photonSettings());
    expectFinite(r);
    EXPECT_EQ(r.stats.photonsStored, 0u);
}

TEST(HardCases, KLargerThanThePhotonsStored) {
    Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    RenderSettings s = photonSettings(40);
    s.estimator = Estimator::kKnn;
    s.k = 64;
    expectFinite(render(scene, s));
}

TEST(HardCases, CameraInsideAGlassSphere) {
    Scene scene = loadScene(test::scenePath("glass_mirror_box.gltf"));
    // Put the camera at the centre of the glass sphere (the 'glass' material's triangles).
    Bounds glass;
    for (size_t t = 0; t < scene.triangleCount(); ++t)
        if (scene.materials[scene.materialIndex[t]].transmission > 0)
            for (int v = 0; v < 3; ++v) glass.extend(scene.positions[3 * t + v]);
    ASSERT_FALSE(glass.empty());
    scene.cameras.at(0).worldFromCamera[3] = glm::vec4(glass.center(), 1.0f);
    expectFinite(render(scene, photonSettings()));
}

// Scaling the scene by 1e-3 or 1e4 (camera too) leaves a photon-mapped image as it
// was: radii and grid cells follow the scene's size.
TEST(HardCases, ScaledScenesWithPhotonsGiveTheSameImage) {
    Scene base = loadScene(test::scenePath("cornell_box.gltf"));
    RenderSettings s = photonSettings(20000);
    const double reference = test::meanOf(render(base, s).image);
    ASSERT_GT(reference, 0.0);
    for (float scale : {1e-3f, 1e4f}) {
        SCOPED_TRACE(scale);
        Scene scaled = base;
        for (auto& p : scaled.positions) p *= scale;
        scaled.bounds.min *= scale;
        scaled.bounds.max *= scale;
        for (auto& c : scaled.cameras)
            c.worldFromCamera[3] = glm::vec4(glm::vec3(c.worldFromCamera[3]) * scale, 1);
        Result r = render(scaled, s);
        expectFinite(r);
        EXPECT_NEAR(test::meanOf(r.image), reference, 0.02 * reference);
    }
}

}  // namespace pf
