#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/error.h"
#include "render_settings.h"
#include "support/test_paths.h"

namespace pf {
namespace {

nlohmann::json schema() {
    std::ifstream in(test::sourceDir() / "api" / "render_settings.schema.json");
    return nlohmann::json::parse(in);
}

std::string errorOf(const nlohmann::json& j) {
    try {
        RenderSettings::fromJson(j);
    } catch (const SettingsError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(RenderSettings, DefaultsMatchTheSchema) {
    const nlohmann::json defaults = RenderSettings{}.toJson();
    const nlohmann::json all = schema();
    const nlohmann::json& properties = all["properties"];
    ASSERT_EQ(properties.size(), defaults.size());
    for (const auto& [key, value] : defaults.items()) {
        ASSERT_TRUE(properties.contains(key)) << key << " is not in the schema";
        EXPECT_EQ(properties[key]["default"], value) << key;
    }
}

TEST(RenderSettings, SchemaLimitsAreEnforced) {
    const nlohmann::json all = schema();
    for (const auto& [key, p] : all["properties"].items()) {
        if (p.contains("minimum") && p["type"] != "string" && p["minimum"].get<double>() > -1e9) {
            const double below = p["minimum"].get<double>() - 1;
            EXPECT_NE(errorOf({{key, below}}), "") << key << " accepted " << below;
            EXPECT_EQ(errorOf({{key, p["minimum"]}}), "") << key;
        }
        if (p.contains("maximum")) {
            const double max = p["maximum"].get<double>();
            const double above = max + std::max(1.0, std::abs(max) * 1e-6);
            EXPECT_NE(errorOf({{key, above}}), "") << key << " accepted " << above;
            EXPECT_EQ(errorOf({{key, p["maximum"]}}), "") << key;
        }
    }
}

TEST(RenderSettings, ReadsGivenKeysOverDefaults) {
    auto s = RenderSettings::fromJson({{"width", 32}, {"passes", 3}, {"toneCurve", "aces"}, {"timeLimit", 1.5}});
    EXPECT_EQ(s.width, 32);
    EXPECT_EQ(s.height, 480);
    EXPECT_EQ(s.passes, 3);
    EXPECT_EQ(s.toneCurve, "aces");
    EXPECT_DOUBLE_EQ(s.timeLimit, 1.5);
    EXPECT_EQ(RenderSettings::fromJson(s.toJson()).toJson(), s.toJson());
}

TEST(RenderSettings, RefusesUnknownKeysByName) {
    EXPECT_NE(errorOf({{"widht", 32}}).find("/widht is not a render setting"), std::string::npos);
}

TEST(RenderSettings, RefusesWrongTypesAndAbsurdValues) {
    EXPECT_NE(errorOf({{"width", "wide"}}).find("/width must be an integer"), std::string::npos);
    EXPECT_NE(errorOf({{"width", 3.5}}).find("/width must be an integer"), std::string::npos);
    EXPECT_NE(errorOf({{"width", 1e300}}).find("/width is out of range"), std::string::npos);
    EXPECT_NE(errorOf({{"passes", -1}}), "");
    EXPECT_NE(errorOf({{"seed", -1}}), "");
    EXPECT_NE(errorOf({{"toneCurve", "filmic"}}).find("toneCurve"), std::string::npos);
    EXPECT_NE(errorOf(nlohmann::json::array()).find("must be a JSON object"), std::string::npos);
    EXPECT_EQ(errorOf({{"width", 64.0}}), "");  // a whole float is an integer
}

}  // namespace pf
