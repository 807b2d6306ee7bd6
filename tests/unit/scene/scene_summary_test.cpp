#include "scene/scene_summary.h"

#include <gtest/gtest.h>

#include "scene/gltf_loader.h"
#include "support/test_paths.h"

namespace pf {
namespace {

TEST(SceneSummary, DescribesMaterialKindsLightsAndCameras) {
    const nlohmann::json s =
        describeScene(loadScene(test::scenePath("glass_mirror_box.gltf")));
    EXPECT_EQ(s["triangles"], 1932);
    EXPECT_EQ(s["emissiveTriangles"], 2);
    EXPECT_EQ(s["materialKinds"]["glassSolid"], nlohmann::json::array({"glass"}));
    EXPECT_EQ(s["materialKinds"]["mirror"], nlohmann::json::array({"mirror"}));
    EXPECT_EQ(s["materialKinds"]["emissive"], nlohmann::json::array({"light"}));
    EXPECT_EQ(s["materialKinds"]["diffuse"].size(), 4u);  // white, red, green, light
    bool foundGlass = false;
    for (const auto& m : s["materials"]) {
        if (m["name"] != "glass") continue;
        foundGlass = true;
        EXPECT_EQ(m["glass"], "solid (refracts, KHR_materials_volume thickness > 0)");
        EXPECT_EQ(m["triangles"], 960);
    }
    EXPECT_TRUE(foundGlass);
    EXPECT_EQ(s["cameras"].size(), 1u);
    EXPECT_EQ(s["bounds"]["max"], nlohmann::json::array({1.0, 2.0, 1.0}));
    EXPECT_TRUE(s["warnings"].empty());
}

TEST(SceneSummary, SaysThinWalledGlassTransmitsWithoutBending) {
    const nlohmann::json s = describeScene(loadScene(test::scenePath("thin_glass.gltf")));
    EXPECT_EQ(s["materialKinds"]["glassThinWalled"],
              nlohmann::json::array({"thin_glass"}));
    for (const auto& m : s["materials"]) {
        if (m["name"] == "thin_glass") {
            EXPECT_EQ(m["glass"], "thin-walled (transmits without bending)");
        }
    }
    const nlohmann::json ring =
        describeScene(loadScene(test::scenePath("caustic_ring.gltf")));
    EXPECT_EQ(ring["lights"]["point"], 1);
    EXPECT_EQ(ring["lights"]["list"][0]["units"], "W/sr");
}

}  // namespace
}  // namespace pf
