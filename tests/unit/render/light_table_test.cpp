#include <gtest/gtest.h>

#include "render/light_table.h"
#include "render/render_plan.h"
#include "render/scene_packing.h"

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

namespace pf {
namespace {

// Four suns (1 W/m^2) over a floor, and three light portals (PHOTONFARM_light_portals):
// a 2 x 1 skylight (suns 0 and 2), a 1 x 2 door in an x wall (sun 1), a 1 x 1 slit
// (sun 0). Sun 0 shines down, sun 1 along -x, sun 2 along -z (edge-on to the skylight),
// sun 3 down (no portal lists it).
Scene sunsAndPortals() {
    Scene s;
    s.materials.resize(1);
    s.positions = {{-2, 0, -2}, {2, 0, -2}, {0, 0, 2}};
    s.materialIndex = {0};
    for (auto& v : s.positions) s.bounds.extend(v);
    for (const glm::vec3 d : {glm::vec3(0, -1, 0), glm::vec3(-1, 0, 0), glm::vec3(0, 0, -1), glm::vec3(0, -1, 0)}) {
        PunctualLight l;
        l.type = PunctualLight::Type::kDirectional;
        l.name = "sun " + std::to_string(s.lights.size());
        l.direction = d;
        l.intensity = glm::vec3(1);
        s.lights.push_back(l);
    }
    auto portal = [&](const char* name, glm::vec3 corner, glm::vec3 u, glm::vec3 v, std::vector<uint32_t> lights) {
        LightPortal p;
        p.name = name;
        p.corner = corner;
        p.edgeU = u;
        p.edgeV = v;
        p.lights = lights;
        s.portals.push_back(p);
    };
    portal("skylight", {0, 2, 0}, {2, 0, 0}, {0, 0, 1}, {0, 2});
    portal("door", {2, 0, 0}, {0, 0, 1}, {0, 2, 0}, {1});
    portal("slit", {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {0});
    return s;
}

}  // namespace

// Each sun's portals, as it sees them: only those that list it and are not edge-on to
// it, each with its projected area and the cdf by it; the sun's power (what it is
// selected by) is E x their projected area, or E x pi R^2 over the disc without them.
TEST(LightTable, SunsEmitThroughThePortalsThatPassThem) {
    const Scene s = sunsAndPortals();
    const LightTable t = buildLightTable(s, {0});
    ASSERT_EQ(t.lights.size(), 4u);
    ASSERT_EQ(t.portals.size(), 3u);  // sun 0: skylight, slit; sun 1: door
    const gpu::GpuLight &a = t.lights[0], &b = t.lights[1], &c = t.lights[2], &d = t.lights[3];
    EXPECT_EQ(a.meta.y, 0u);
    EXPECT_EQ(a.meta.z, 2u);
    EXPECT_FLOAT_EQ(a.params.z, 3.0f);
    EXPECT_FLOAT_EQ(t.portals[0].edgeU.w, 2.0f);
    EXPECT_FLOAT_EQ(t.portals[0].corner.w, 2.0f / 3.0f);
    EXPECT_EQ(t.portals[1].corner, glm::vec4(0, 1, 0, 1));  // the slit, last: cdf 1
    EXPECT_EQ(b.meta.y, 2u);
    EXPECT_EQ(b.meta.z, 1u);
    EXPECT_FLOAT_EQ(b.params.z, 2.0f);
    EXPECT_EQ(t.portals[2].edgeV, glm::vec4(0, 2, 0, 0));
    EXPECT_EQ(c.meta.z, 0u);  // edge-on to the skylight: over the disc
    EXPECT_EQ(d.meta.z, 0u);  // listed by none
    const double pi = 3.14159265358979, r = 0.5 * glm::length(s.bounds.extent());
    const double disc = pi * r * r, total = 3 + 2 + 2 * disc;
    EXPECT_NEAR(t.totalPower, total, 1e-5 * total);
    EXPECT_NEAR(a.params.x, 3 / total, 1e-6);
    EXPECT_NEAR(b.params.x, 2 / total, 1e-6);
    EXPECT_NEAR(c.params.x, disc / total, 1e-6);
}

// photonfarm info's light-emission lines say which portals a sun emits through, and
// why a sun of a scene with portals does not.
TEST(LightTable, ThePlanSaysWhichPortalsEachSunEmitsThrough) {
    const Scene s = sunsAndPortals();
    PackedScene packed;
    packed.lights = buildLightTable(s, {0});
    packed.sceneScale = 0.5f * glm::length(s.bounds.extent());
    SceneFeatures f;
    f.lights = f.pointLit = f.directionalLights = f.guidedLights = true;
    const RenderSettings settings;
    const std::vector<LightEmission> e = planLightEmission(s, packed, planRender(f, settings), settings);
    ASSERT_EQ(e.size(), 4u);
    EXPECT_EQ(e[0].portals, (std::vector<std::string>{"skylight", "slit"}));
    EXPECT_NE(e[0].line().find("(1 W/m^2, 3 W through its portals, "), std::string::npos) << e[0].line();
    EXPECT_NE(e[0].emission.find("its light portals 'skylight', 'slit' (3 m^2, 3 m^2 across its direction; "
                                 "photons start upstream of the scene and are traced through them, each portal "
                                 "by its projected area)"),
              std::string::npos)
        << e[0].emission;
    EXPECT_NE(e[1].emission.find("its light portal 'door' (2 m^2, 2 m^2 across its direction"), std::string::npos)
        << e[1].emission;
    EXPECT_TRUE(e[2].portals.empty());
    EXPECT_NE(e[2].emission.find("its emission disc (radius "), std::string::npos) << e[2].emission;
    EXPECT_NE(e[2].emission.find("(its light portals are edge-on to it)"), std::string::npos) << e[2].emission;
    EXPECT_NE(e[3].emission.find("(no light portal lists it)"), std::string::npos) << e[3].emission;
    EXPECT_NE(e[3].line().find("W through the scene"), std::string::npos) << e[3].line();
    EXPECT_EQ(e[0].toJson()["portals"], nlohmann::json::array({"skylight", "slit"}));
}

}  // namespace pf
