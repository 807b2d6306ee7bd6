// Glossy surfaces end to end (docs/materials.md): direct light on a GGX surface by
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

}  // namespace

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
