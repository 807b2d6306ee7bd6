// api/openapi.yaml and the server's registered routes are the same set (STYLE.md 11).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>

#include "server.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

// "METHOD /path" for every operation under `paths:` (two-space path keys, four-space
// method keys: the layout openapi.yaml keeps).
std::set<std::string> documentedRoutes() {
    std::ifstream in(test::sourceDir() / "api" / "openapi.yaml");
    std::set<std::string> out;
    std::string line, path;
    bool inPaths = false;
    const std::regex pathKey(R"(^  (/[^:]*):\s*$)"), methodKey(R"(^    (get|post|put|delete|patch):.*$)");
    std::smatch m;
    while (std::getline(in, line)) {
        if (line == "paths:") inPaths = true;
        else if (!line.empty() && line[0] != ' ' && line[0] != '#') inPaths = false;
        if (!inPaths) continue;
        if (std::regex_match(line, m, pathKey)) path = m[1];
        else if (std::regex_match(line, m, methodKey) && !path.empty()) {
            std::string method = m[1];
            for (auto& c : method) c = char(std::toupper(c));
            out.insert(method + " " + path);
        }
    }
    return out;
}

TEST(OpenApi, DocumentedAndRegisteredRoutesAreTheSameSet) {
    const std::set<std::string> documented = documentedRoutes();
    ASSERT_GT(documented.size(), 15u);
    ServerConfig config;
    config.dataDir = test::scratchDir("routes");
    config.noAuth = true;
    SystemClock clock;
    Server server(config, clock);
    const auto registered = server.routes();
    const std::set<std::string> registeredSet(registered.begin(), registered.end());
    for (const auto& r : documented) EXPECT_TRUE(registeredSet.count(r)) << "documented, not registered: " << r;
    for (const auto& r : registeredSet) EXPECT_TRUE(documented.count(r)) << "registered, not documented: " << r;
}

// The spec carries the settings schema (scripts/sync-openapi-settings copies
// api/render_settings.schema.json, the source the server embeds, into it) instead of a
// file $ref, which client generators do not resolve. That the copy is current is
// OpenApi.SettingsCopyIsCurrent's and OpenApi.ValidOpenApi31's to check.
TEST(OpenApi, SettingsSchemaIsCarriedNotReferenced) {
    std::ifstream in(test::sourceDir() / "api" / "openapi.yaml");
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text.find("render_settings.schema.json'"), std::string::npos) << "a $ref to the file";
    EXPECT_NE(text.find("    # ---- Generated from api/render_settings.schema.json by scripts/sync-openapi-settings"),
              std::string::npos);
    EXPECT_NE(text.find("\n    RenderSettings:\n"), std::string::npos);
    EXPECT_NE(text.find("openapi: 3.1"), std::string::npos);
}

}  // namespace
}  // namespace pf::server
