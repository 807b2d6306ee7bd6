#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "common/error.h"
#include "api/render_settings.h"
#include "support/test_paths.h"

namespace pf {
namespace {

nlohmann::json schema() {
    std::ifstream in(test::sourceDir() / "api" / "render_settings.schema.json");
    return nlohmann::json::parse(in);
}

// Every property: the top-level ones and the frame settings ($defs/frame, via allOf).
nlohmann::json allProperties() {
    const nlohmann::json all = schema();
    nlohmann::json properties = all["properties"];
    EXPECT_EQ(all["allOf"][0]["$ref"], "#/$defs/frame");
    EXPECT_EQ(all["unevaluatedProperties"], false);
    for (const auto& [key, p] : all["$defs"]["frame"]["properties"].items()) properties[key] = p;
    return properties;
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
    const nlohmann::json properties = allProperties();
    for (const auto& [key, value] : defaults.items()) {
        ASSERT_TRUE(properties.contains(key)) << key << " is not in the schema";
        EXPECT_EQ(properties[key]["default"], value) << key;
    }
    // What toJson leaves out when unset is the schema's null default.
    for (const auto& [key, p] : properties.items()) {
        if (!defaults.contains(key)) {
            EXPECT_TRUE(p["default"].is_null()) << key << " is missing from toJson";
        }
    }
    EXPECT_EQ(properties.size(), defaults.size() + 3);  // time, cameraTransform, yfov
}

TEST(RenderSettings, SchemaLimitsAreEnforced) {
    const nlohmann::json properties = allProperties();  // items() of a temporary would dangle
    for (const auto& [key, p] : properties.items()) {
        if (p.contains("minItems")) continue;  // an array: its own test below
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
    EXPECT_EQ(s.toneCurve, ToneCurve::kAces);
    EXPECT_DOUBLE_EQ(s.timeLimit, 1.5);
    EXPECT_EQ(RenderSettings::fromJson(s.toJson()).toJson(), s.toJson());
}

// environment is a colour "r,g,b" (three finite numbers >= 0) or a file; what looks
// like a colour and is not one is refused, naming the key.
TEST(RenderSettings, EnvironmentIsAColourOrAFile) {
    const auto colour = RenderSettings::fromJson({{"environment", "1,0.5,2e-1"}}).environmentColour();
    ASSERT_TRUE(colour.has_value());
    EXPECT_EQ(*colour, (std::array<double, 3>{1.0, 0.5, 0.2}));
    EXPECT_FALSE(RenderSettings::fromJson({{"environment", "skies/noon,2.hdr"}}).environmentColour());
    EXPECT_FALSE(RenderSettings::fromJson({{"environment", "sky.exr"}}).environmentColour());
    EXPECT_FALSE(RenderSettings{}.environmentColour());
    for (const char* bad : {"1,2", "1,-1,0", "1,,1", "1,2,3,4", "1e999,0,0"})
        EXPECT_NE(errorOf({{"environment", bad}}).find("/environment a colour must be three finite numbers"),
                  std::string::npos)
            << bad;
    EXPECT_NE(errorOf({{"environment", 3}}).find("/environment must be a string"), std::string::npos);
    const RenderSettings s = RenderSettings::fromJson(
        {{"environment", "0.1,0.2,0.3"}, {"environmentStrength", 2.5}, {"environmentRotation", -90}});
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

namespace {

// The schema's enum list of E's key beside E's table: the same names, in the same order,
// each parsing back to its value, and the default in the table.
template <class E>
void expectEnumIsTheSchemas(const nlohmann::json& properties) {
    const std::string key(SettingEnum<E>::kKey);
    SCOPED_TRACE(key);
    ASSERT_TRUE(properties.contains(key));
    EXPECT_EQ(properties[key]["type"], "string");
    EXPECT_EQ(properties[key]["enum"].get<std::vector<std::string>>(), settingNames<E>());
    for (const SettingName<E>& n : SettingEnum<E>::kNames) {
        EXPECT_EQ(toString(n.value), n.name);
        EXPECT_EQ(parseSetting<E>(n.name), n.value);
        EXPECT_EQ(RenderSettings::fromJson({{key, std::string(n.name)}}).toJson()[key], std::string(n.name));
    }
    EXPECT_FALSE(parseSetting<E>("")) << "no empty name";
}

}  // namespace

// Each string choice is an enum whose spellings are written once (api/setting_enums.h):
// they are the schema's, and every enum of the schema has its table.
TEST(RenderSettings, ChoicesAreTheSchemasEnums) {
    const nlohmann::json properties = allProperties();
    expectEnumIsTheSchemas<ToneCurve>(properties);
    expectEnumIsTheSchemas<PhotonMapBuilderKind>(properties);
    expectEnumIsTheSchemas<Estimator>(properties);
    expectEnumIsTheSchemas<CausticMapMode>(properties);
    expectEnumIsTheSchemas<EmissionGuideMode>(properties);
    expectEnumIsTheSchemas<CameraConnectionsMode>(properties);
    std::set<std::string> schemaEnums, ours;
    for (const auto& [key, p] : properties.items())
        if (p.contains("enum")) schemaEnums.insert(key);
    for (std::string_view key : kSettingEnumKeys) EXPECT_TRUE(ours.insert(std::string(key)).second) << key;
    EXPECT_EQ(ours, schemaEnums);
}

// A name outside the list is refused naming the key and every accepted name.
TEST(RenderSettings, RefusesUnknownChoicesNamingTheAcceptedOnes) {
    EXPECT_EQ(errorOf({{"toneCurve", "filmic"}}),
              "RenderSettings: /toneCurve must be one of \"clamp\", \"aces\", got \"filmic\"");
    EXPECT_EQ(errorOf({{"photonMap", "kdtree"}}),
              "RenderSettings: /photonMap must be one of \"bitonic\", \"stencil\", \"counting\", got \"kdtree\"");
    EXPECT_EQ(errorOf({{"estimator", "fast"}}),
              "RenderSettings: /estimator must be one of \"auto\", \"sppm\", \"progressive\", \"knn\", "
              "\"radius\", got \"fast\"");
    EXPECT_EQ(errorOf({{"causticMap", "yes"}}),
              "RenderSettings: /causticMap must be one of \"auto\", \"on\", \"off\", got \"yes\"");
    EXPECT_EQ(errorOf({{"emissionGuide", "On"}}),
              "RenderSettings: /emissionGuide must be one of \"auto\", \"all\", \"off\", got \"On\"");
    EXPECT_EQ(errorOf({{"cameraConnections", ""}}),
              "RenderSettings: /cameraConnections must be one of \"auto\", \"off\", \"only\", got \"\"");
    EXPECT_EQ(errorOf({{"estimator", 3}}), "RenderSettings: /estimator must be a string, got 3");
    try {
        settingNamed<Estimator>("fast");
        ADD_FAILURE() << "settingNamed accepted 'fast'";
    } catch (const SettingsError& e) {
        EXPECT_EQ(std::string(e.what()), errorOf({{"estimator", "fast"}})) << "one message, from the CLI's parse too";
    }
}

namespace {

// glTF's convention: columns are the camera's x, y, z axes and its position.
nlohmann::json matrix(std::initializer_list<double> values) { return nlohmann::json(std::vector<double>(values)); }

nlohmann::json rotatedAboutY(double angle, double scale = 1.0) {
    const double c = std::cos(angle) * scale, s = std::sin(angle) * scale;
    return matrix({c, 0, -s, 0, 0, scale, 0, 0, s, 0, c, 0, 1, 2, 3, 1});
}

}  // namespace

TEST(RenderSettings, FrameSettingsRoundTrip) {
    const RenderSettings rest = RenderSettings::fromJson(nlohmann::json::object());
    EXPECT_FALSE(rest.time.has_value());
    EXPECT_FALSE(rest.cameraTransform.has_value());
    EXPECT_EQ(rest.animation, -1);
    EXPECT_FALSE(rest.toJson().contains("time"));
    EXPECT_FALSE(RenderSettings::fromJson({{"time", nullptr}, {"cameraTransform", nullptr}}).time.has_value());

    const nlohmann::json given = {{"time", 1.25}, {"animation", 2}, {"cameraTransform", rotatedAboutY(0.3, 2.0)}};
    const RenderSettings s = RenderSettings::fromJson(given);
    ASSERT_TRUE(s.time.has_value());
    EXPECT_DOUBLE_EQ(*s.time, 1.25);
    EXPECT_EQ(s.animation, 2);
    ASSERT_TRUE(s.cameraTransform.has_value());
    EXPECT_DOUBLE_EQ((*s.cameraTransform)[12], 1.0);
    EXPECT_DOUBLE_EQ((*s.cameraTransform)[14], 3.0);
    const nlohmann::json out = s.toJson();
    EXPECT_EQ(out["time"], given["time"]);
    EXPECT_EQ(out["cameraTransform"], given["cameraTransform"]);
    EXPECT_EQ(RenderSettings::fromJson(out).toJson(), out);
    EXPECT_EQ(errorOf({{"time", 0}}), "");
}

TEST(RenderSettings, RefusesBadTimes) {
    EXPECT_NE(errorOf({{"time", -0.5}}).find("/time must be in [0"), std::string::npos);
    EXPECT_NE(errorOf({{"time", "1s"}}).find("/time must be a number"), std::string::npos);
    EXPECT_NE(errorOf({{"time", nlohmann::json(std::nan(""))}}).find("/time must be finite"), std::string::npos);
    EXPECT_NE(errorOf({{"time", nlohmann::json(INFINITY)}}).find("/time must be finite"), std::string::npos);
    EXPECT_NE(errorOf({{"time", 2e9}}).find("/time must be in"), std::string::npos);
    RenderSettings s;
    s.time = std::nan("");
    EXPECT_THROW(s.validate(), SettingsError);
}

TEST(RenderSettings, RefusesBadAnimationIndices) {
    EXPECT_NE(errorOf({{"animation", -2}}).find("/animation must be in [-1"), std::string::npos);
    EXPECT_NE(errorOf({{"animation", 0.5}}).find("/animation must be an integer"), std::string::npos);
    EXPECT_NE(errorOf({{"animation", "walk"}}).find("/animation must be an integer"), std::string::npos);
    EXPECT_NE(errorOf({{"animation", 70000}}).find("/animation must be in"), std::string::npos);
}

TEST(RenderSettings, RefusesCameraTransformsThatAreNoPose) {
    const nlohmann::json identity = matrix({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
    EXPECT_EQ(errorOf({{"cameraTransform", identity}}), "");
    EXPECT_NE(errorOf({{"cameraTransform", "identity"}}).find("/cameraTransform must be an array of 16 numbers"),
              std::string::npos);
    EXPECT_NE(errorOf({{"cameraTransform", matrix({1, 0, 0, 1})}}).find("must have 16 numbers"), std::string::npos);
    nlohmann::json seventeen = identity;
    seventeen.push_back(0);
    EXPECT_NE(errorOf({{"cameraTransform", seventeen}}).find("got 17"), std::string::npos);
    nlohmann::json text = identity;
    text[5] = "one";
    EXPECT_NE(errorOf({{"cameraTransform", text}}).find("/cameraTransform/5 must be a number"), std::string::npos);
    nlohmann::json nan = identity;
    nan[12] = std::nan("");
    EXPECT_NE(errorOf({{"cameraTransform", nan}}).find("element 12 is not finite"), std::string::npos);
    EXPECT_NE(errorOf({{"cameraTransform", matrix({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1})}})
                  .find("is singular"),
              std::string::npos);
    EXPECT_NE(errorOf({{"cameraTransform", matrix({1, 0, 0, 0, 0.6, 0.8, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})}})
                  .find("is sheared"),
              std::string::npos);
    EXPECT_NE(errorOf({{"cameraTransform", matrix({2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})}})
                  .find("scales its axes unequally"),
              std::string::npos);
    EXPECT_NE(errorOf({{"cameraTransform", matrix({-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})}})
                  .find("mirrors"),
              std::string::npos);
    EXPECT_NE(errorOf({{"cameraTransform", matrix({1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})}})
                  .find("last row of (0, 0, 0, 1)"),
              std::string::npos);
    EXPECT_EQ(errorOf({{"cameraTransform", rotatedAboutY(2.0, 0.25)}}), "");  // uniform scale is fine
}

}  // namespace pf

namespace pf {

TEST(RenderSettings, SchemaDescribesTheFrameSettings) {
    const nlohmann::json frame = schema()["$defs"]["frame"]["properties"];
    EXPECT_EQ(frame["cameraTransform"]["minItems"], 16);
    EXPECT_EQ(frame["cameraTransform"]["maxItems"], 16);
    EXPECT_EQ(frame["cameraTransform"]["items"]["type"], "number");
    EXPECT_EQ(frame["time"]["minimum"], 0);
    EXPECT_EQ(frame["time"]["type"], nlohmann::json({"number", "null"}));
    EXPECT_EQ(frame["animation"]["minimum"], -1);
    EXPECT_EQ(frame["yfov"]["type"], nlohmann::json({"number", "null"}));
}

// yfov replaces the camera's field of view (an interactive view's zoom, sent by its
// "Render this view"): read, written back, absent by default, finite and in range.
TEST(RenderSettings, YfovIsOptionalAndInRange) {
    EXPECT_FALSE(RenderSettings{}.yfov);
    EXPECT_FALSE(RenderSettings{}.toJson().contains("yfov"));
    const RenderSettings s = RenderSettings::fromJson({{"yfov", 0.5}});
    ASSERT_TRUE(s.yfov);
    EXPECT_DOUBLE_EQ(*s.yfov, 0.5);
    EXPECT_EQ(RenderSettings::fromJson(s.toJson()).toJson(), s.toJson());
    EXPECT_FALSE(RenderSettings::fromJson({{"yfov", nullptr}}).yfov);
    EXPECT_NE(errorOf({{"yfov", 0.0}}).find("yfov"), std::string::npos);
    EXPECT_NE(errorOf({{"yfov", 3.2}}).find("yfov"), std::string::npos);
    EXPECT_NE(errorOf({{"yfov", "wide"}}).find("yfov"), std::string::npos);
}

// renderPasses is a list of the schema's names, each at most once, [] by default; an
// unknown name or a repeat is refused naming its place in the list.
TEST(RenderSettings, RenderPassesAreTheSchemasNamesEachOnce) {
    const nlohmann::json p = allProperties()["renderPasses"];
    EXPECT_EQ(p["type"], "array");
    EXPECT_EQ(p["uniqueItems"], true);
    EXPECT_EQ(p["items"]["enum"].get<std::vector<std::string>>(), settingNames<RenderPass>());
    EXPECT_TRUE(RenderSettings{}.renderPasses.empty());
    const RenderSettings s = RenderSettings::fromJson({{"renderPasses", {"normal", "depth", "objectIndex"}}});
    EXPECT_EQ(s.renderPasses, (std::vector<RenderPass>{RenderPass::kNormal, RenderPass::kDepth,
                                                       RenderPass::kObjectIndex}));
    EXPECT_TRUE(s.wants(RenderPass::kDepth));
    EXPECT_FALSE(s.wants(RenderPass::kAlbedo));
    EXPECT_EQ(s.toJson()["renderPasses"], nlohmann::json({"normal", "depth", "objectIndex"}));
    EXPECT_EQ(RenderSettings::fromJson(s.toJson()).toJson(), s.toJson());
    EXPECT_EQ(errorOf({{"renderPasses", {"depth", "z"}}}),
              "RenderSettings: /renderPasses/1 must be one of \"depth\", \"normal\", \"position\", \"albedo\", "
              "\"denoisingNormal\", \"objectIndex\", \"materialIndex\", got \"z\"");
    EXPECT_EQ(errorOf({{"renderPasses", {"depth", "depth"}}}), "RenderSettings: /renderPasses/1 repeats \"depth\"");
    EXPECT_EQ(errorOf({{"renderPasses", "depth"}}),
              "RenderSettings: /renderPasses must be an array of names, got \"depth\"");
    EXPECT_EQ(errorOf({{"renderPasses", {3}}}), "RenderSettings: /renderPasses/0 must be a string, got 3");
}

}  // namespace pf
