#include <gtest/gtest.h>

#include "render/light_table.h"

namespace pf {
namespace {

// Two emissive triangles (areas 0.5 and 2) and one point light.
Scene twoTrianglesAndAPointLight() {
    Scene s;
    s.materials.resize(2);
    s.materials[0].emission = glm::vec3(0);
    s.materials[1].emission = glm::vec3(2);
    auto add = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t m) {
        s.positions.insert(s.positions.end(), {a, b, c});
        s.materialIndex.push_back(m);
    };
    add({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1);   // area 0.5
    add({0, 0, 0}, {2, 0, 0}, {0, 2, 0}, 0);   // not emissive
    add({0, 0, 0}, {2, 0, 0}, {0, 2, 0}, 1);   // area 2
    PunctualLight p;
    p.intensity = glm::vec3(1);
    s.lights.push_back(p);
    for (auto& v : s.positions) s.bounds.extend(v);
    return s;
}

}  // namespace

TEST(LightTable, SelectsInProportionToPower) {
    Scene s = twoTrianglesAndAPointLight();
    LightTable t = buildLightTable(s, {2, 1, 0});  // GPU slots in a permuted order
    ASSERT_EQ(t.lights.size(), 3u);
    const double pi = 3.14159265358979;
    const double powers[] = {pi * 2.0 * 2.0, pi * 0.5 * 2.0, 4 * pi * 1.0};
    const double total = powers[0] + powers[1] + powers[2];
    EXPECT_NEAR(t.totalPower, total, 1e-6 * total);
    double cdf = 0;
    for (int i = 0; i < 3; ++i) {
        cdf += powers[i] / total;
        EXPECT_NEAR(t.lights[i].params.x, powers[i] / total, 1e-6);
        EXPECT_NEAR(t.lights[i].params.y, cdf, 1e-6);
    }
    EXPECT_EQ(t.lights.back().params.y, 1.0f);
    // Entries name GPU slots: slot 0 holds scene triangle 2.
    EXPECT_EQ(t.lights[0].meta.x, LIGHT_TRIANGLE);
    EXPECT_EQ(t.lights[0].meta.y, 0u);
    EXPECT_EQ(t.lights[1].meta.y, 2u);
    EXPECT_EQ(t.lights[2].meta.x, LIGHT_POINT);
    // Each entry names what it came from: the triangles' material, the light's index.
    EXPECT_EQ(t.source, (std::vector<uint32_t>{1, 1, 0}));
}

TEST(LightTable, DarkLightsAreLeftOut) {
    Scene s = twoTrianglesAndAPointLight();
    s.lights[0].intensity = glm::vec3(0);
    s.materials[1].emission = glm::vec3(0);
    EXPECT_TRUE(buildLightTable(s, {0, 1, 2}).lights.empty());
}

// A dark light has no entry, and the lights after it are still named by their index.
TEST(LightTable, EntriesNameTheirSceneLight) {
    Scene s = twoTrianglesAndAPointLight();
    s.materials[1].emission = glm::vec3(0);
    s.lights[0].intensity = glm::vec3(0);
    PunctualLight bright;
    bright.intensity = glm::vec3(1);
    s.lights.push_back(bright);
    const LightTable t = buildLightTable(s, {0, 1, 2});
    ASSERT_EQ(t.lights.size(), 1u);
    EXPECT_EQ(t.source, (std::vector<uint32_t>{1}));
}

TEST(LightTable, SpotConeIsStoredAsCosines) {
    Scene s;
    PunctualLight p;
    p.type = PunctualLight::Type::kSpot;
    p.intensity = glm::vec3(1);
    p.innerConeAngle = 0.2f;
    p.outerConeAngle = 0.5f;
    s.lights.push_back(p);
    auto t = buildLightTable(s, {});
    ASSERT_EQ(t.lights.size(), 1u);
    EXPECT_FLOAT_EQ(t.lights[0].params.z, std::cos(0.5f));
    EXPECT_FLOAT_EQ(t.lights[0].params.w, std::cos(0.2f));
}

// Emission-guide ordinals (GpuLight.meta.w): suns first, whatever the file's order, so
// that emissionGuide "auto" guides the first directionalLights ordinals and "all" every
// punctual light; area lights have none.
TEST(LightTable, SunsTakeTheFirstGuideOrdinals) {
    Scene s;
    PunctualLight point, sun;
    point.type = PunctualLight::Type::kPoint;
    point.intensity = glm::vec3(1);
    sun.type = PunctualLight::Type::kDirectional;
    sun.intensity = glm::vec3(1);
    sun.direction = glm::vec3(0, -1, 0);
    s.lights = {point, sun, point};
    const LightTable t = buildLightTable(s, {});
    ASSERT_EQ(t.lights.size(), 3u);
    EXPECT_EQ(t.guidedLights, 3u);
    EXPECT_EQ(t.directionalLights, 1u);
    EXPECT_EQ(t.lights[1].meta.w, 1u) << "the sun";
    EXPECT_EQ(t.lights[0].meta.w, 2u);
    EXPECT_EQ(t.lights[2].meta.w, 3u);
}

}  // namespace pf
