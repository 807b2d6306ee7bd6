// One rule for what a material is (scene/material_lobes.h): the shader variant packing
// compiles (featuresOf) and the kind `photonfarm info` lists (describeScene) are made
// from the same lobes, so info never calls a material one thing while the renderer
// compiles another (issue 28, item 4: a smooth plastic was "glossy" in info but
// compiled the mirror code).
#include <gtest/gtest.h>

#include <string>

#include "bvh/bvh_builder.h"
#include "render/render_plan.h"
#include "render/scene_packing.h"
#include "scene/material_lobes.h"
#include "scene/scene_summary.h"
#include "support/scene_builder.h"

namespace pf {
namespace {

struct Case {
    const char* what;
    Material material;
    const char* kind;  // what info lists it as
    bool mirror, glass, microfacet;
};

Material with(float metallic, float transmission, float roughness, float specular) {
    Material m = test::diffuse(0.5f);
    m.name = "probe";
    m.metallic = metallic;
    m.transmission = transmission;
    m.roughness = roughness;
    m.specular = specular;
    return m;
}

std::vector<Case> cases() {
    Material texturedRoughMetal = with(1, 0, 0.6f, 0);
    texturedRoughMetal.metallicRoughnessTexture = 0;  // a texel may make it smooth
    return {
        {"Lambertian", with(0, 0, 1, 0), "diffuse", false, false, false},
        {"smooth plastic", with(0, 0, 0, 1), "mirror", true, false, true},
        {"rough plastic", with(0, 0, 0.6f, 1), "glossy", false, false, true},
        {"smooth metal", with(1, 0, 0, 0), "mirror", true, false, false},
        {"rough metal", with(1, 0, 0.6f, 0), "glossy", false, false, true},
        {"rough metal with a roughness texture", texturedRoughMetal, "mirror", true, false, true},
        {"smooth glass", with(0, 1, 0, 1), "glass", false, true, false},
        {"rough glass", with(0, 1, 0.6f, 1), "glass", false, true, true},
        {"rough metal with transmission", with(1, 1, 0.6f, 0), "glossy", false, false, true},
    };
}

TEST(SceneFeatures, InfosKindAndTheCompiledLobesComeFromOneRule) {
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.what);
        test::SceneBuilder b;
        b.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, b.material(c.material));
        Scene scene = b.build();
        Texture texel;
        texel.name = "roughness";
        texel.width = texel.height = 1;
        texel.rgba = {1, 0.05f, 1, 1};
        scene.textures.push_back(texel);
        const PackedScene packed = packScene(scene, buildBvh(scene.positions));
        const SceneFeatures& f = packed.features;
        EXPECT_EQ(f.mirror, c.mirror);
        EXPECT_EQ(f.glass, c.glass);
        EXPECT_EQ(f.microfacet, c.microfacet);
        // Caustic photons are aimed at the mirrors and glass of that rule (the old aim
        // rule skipped the smooth plastic and aimed at the rough metal's transmission).
        EXPECT_EQ(!packed.specularBounds.empty(), c.mirror || c.glass);
        EXPECT_EQ(scene.hasMirror(), c.mirror);  // the Scene's own question, the same rule
        EXPECT_EQ(scene.hasGlass(), c.glass);
        const nlohmann::json summary = describeScene(scene);
        ASSERT_EQ(summary["materials"].size(), 1u);
        EXPECT_EQ(summary["materials"][0]["kind"].get<std::string>(), c.kind);
        EXPECT_EQ(std::string(kindOf(lobesOf(c.material))), c.kind);
        // The plan compiles what info names.
        const RenderPlan plan = planRender(f, RenderSettings{});
        const auto defined = [&](const std::string& name) {
            for (const auto& [key, value] : plan.variant)
                if (key == name) return value == "1";
            ADD_FAILURE() << name << " is not in the variant";
            return false;
        };
        EXPECT_EQ(defined("HAS_MIRROR"), c.mirror);
        EXPECT_EQ(defined("HAS_GLASS"), c.glass);
        EXPECT_EQ(defined("HAS_MICROFACET"), c.microfacet);
    }
}

// Only materials some triangle uses count: an unused glass adds no glass code.
TEST(SceneFeatures, UnusedMaterialsAddNothing) {
    test::SceneBuilder b;
    b.material(with(0, 1, 0, 1));
    b.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, b.material(with(0, 0, 1, 0)));
    const Scene scene = b.build();
    const SceneFeatures f = featuresOf(scene, LightTable{});
    EXPECT_FALSE(f.glass);
    EXPECT_FALSE(f.mirror);
    EXPECT_FALSE(f.lights);
}

}  // namespace
}  // namespace pf
