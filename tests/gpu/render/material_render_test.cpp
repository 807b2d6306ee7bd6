// Materials end to end (docs/materials.md).
// Glossy: direct light on a GGX surface by
// light sampling and BRDF sampling combined by MIS must add up to the closed form.
// Inside a closed cube whose walls all emit L and are white rough conductors
// (roughness 1, alpha 1), a wall seen head-on has radiance L (its emission) plus
// L x E, E its directional albedo at normal incidence: with D = 1/pi and
// G2 = 2 cos / (1 + cos), E = (1/4pi) * 2pi * integral 2c/(1+c) dc = 1 - ln 2.
// Wrong MIS weights (both strategies counted whole, or either one dropped) or a wrong
// light pdf move it by tens of per cent.
#include <gtest/gtest.h>

#include <cmath>

#include "support/render_image.h"
#include "support/scene_builder.h"

namespace pf {
namespace {

// An axis-aligned box [lo, hi] of six inward-facing quads.
void closedBox(test::SceneBuilder& b, glm::vec3 lo, glm::vec3 hi, uint32_t m) {
    const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                            {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    b.quad(c[0], c[1], c[2], c[3], m).quad(c[5], c[4], c[7], c[6], m);
    b.quad(c[4], c[0], c[3], c[7], m).quad(c[1], c[5], c[6], c[2], m);
    b.quad(c[4], c[5], c[1], c[0], m).quad(c[3], c[2], c[6], c[7], m);
}

double meanOf(const Image& img) {
    double s = 0;
    for (float v : img.rgb) s += v;
    return s / img.rgb.size();
}

Scene glowingGlossyCube(float emission) {
    test::SceneBuilder b;
    Material wall;
    wall.baseColor = glm::vec3(1.0f);
    wall.metallic = 1.0f;
    wall.roughness = 1.0f;
    wall.emission = glm::vec3(emission);
    closedBox(b, glm::vec3(-1), glm::vec3(1), b.material(wall));
    b.camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 0.05f);  // the -z wall, nearly head-on
    return b.build();
}

// An axis-aligned box [lo, hi] of six outward-facing quads (a solid).
void solidBox(test::SceneBuilder& b, glm::vec3 lo, glm::vec3 hi, uint32_t m) {
    const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                            {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    b.quad(c[0], c[3], c[2], c[1], m).quad(c[5], c[6], c[7], c[4], m);
    b.quad(c[4], c[7], c[3], c[0], m).quad(c[1], c[2], c[6], c[5], m);
    b.quad(c[4], c[0], c[1], c[5], m).quad(c[3], c[7], c[6], c[2], m);
}

// A glowing wall seen through a glass block 1 m thick, head-on.
Scene wallBehindGlass(glm::vec3 sigma) {
    test::SceneBuilder b;
    Material glow;
    glow.emission = glm::vec3(1.0f);
    glow.baseColor = glm::vec3(0.0f);
    b.quad({-4, -4, -2}, {4, -4, -2}, {4, 4, -2}, {-4, 4, -2}, b.material(glow));
    Material glass;
    glass.baseColor = glm::vec3(1.0f);
    glass.transmission = 1.0f;
    glass.ior = 1.5f;
    glass.thinWalled = false;
    glass.attenuation = sigma;
    solidBox(b, {-1, -1, -1.5f}, {1, 1, -0.5f}, b.material(glass));
    b.camera({0, 0, 1}, {0, 0, -1}, {0, 1, 0}, 0.05f);
    return b.build();
}

}  // namespace

// Beer-Lambert (KHR_materials_volume): through a slab of thickness d the light is
// exp(-sigma d) of what clear glass lets through, less for the internal reflections,
// which run 3d, 5d...: ratio = e^-sd (1 - R^2) / (1 - R^2 e^-2sd), R = 0.04.
TEST(VolumeRender, SolidGlassAttenuatesByBeerLambert) {
    RenderSettings s;
    s.width = 8;
    s.height = 8;
    s.passes = 32;
    s.photons = 0;
    const glm::vec3 sigma(std::log(2.0f), std::log(4.0f), 0.0f);
    const Image clear = test::renderImage(wallBehindGlass(glm::vec3(0.0f)), s);
    const Image tinted = test::renderImage(wallBehindGlass(sigma), s);
    double sums[2][3] = {};
    for (size_t i = 0; i < clear.rgb.size(); ++i) {
        sums[0][i % 3] += clear.rgb[i];
        sums[1][i % 3] += tinted.rgb[i];
    }
    const double r2 = 0.04 * 0.04;
    for (int c = 0; c < 3; ++c) {
        const double t = std::exp(-double(sigma[c]));
        const double expected = t * (1 - r2) / (1 - r2 * t * t);
        EXPECT_NEAR(sums[1][c] / sums[0][c], expected, 0.015) << "channel " << c;
    }
    EXPECT_GT(sums[0][0] / clear.rgb.size() * 3, 0.85);  // clear glass passes (1 - R)^2 / (1 - R^2)
}

TEST(GlossyRender, DirectLightByMisMatchesTheClosedForm) {
    RenderSettings s;
    s.width = 8;
    s.height = 8;
    s.passes = 96;
    s.photons = 0;  // direct light only: emission plus one reflection of it
    const float L = 2.0f;
    const Image img = test::renderImage(glowingGlossyCube(L), s);
    const double albedo = 1.0 - std::log(2.0);
    EXPECT_NEAR(meanOf(img), L * (1.0 + albedo), 0.02 * L * (1.0 + albedo));
}

}  // namespace pf
