// What the tests that talk to a server share: an HTTP client with a bearer token and
// deadlines, the tiny render settings that keep a job quick on llvmpipe, and the few
// calls every service test makes (upload a scene, submit a job, read a job's state).
#pragma once

#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "support/child_process.h"
#include "support/test_paths.h"

namespace pf::test {

// A client of a test server on loopback: token (none when empty) as bearer, connect
// within 5 s, each read within readSeconds.
inline std::unique_ptr<httplib::Client> client(const std::string& url, const std::string& token, int readSeconds = 30) {
    auto c = std::make_unique<httplib::Client>(url);
    if (!token.empty()) c->set_bearer_token_auth(token.c_str());
    c->set_connection_timeout(5, 0);
    c->set_read_timeout(readSeconds, 0);
    return c;
}

// 32 x 24, few photons, a fixed seed.
inline nlohmann::json tinySettings(int passes) {
    return {{"width", 32}, {"height", 24}, {"passes", passes}, {"photons", 2000}, {"seed", 7}};
}

// An answer's JSON body; null without an answer or when it is no JSON.
inline nlohmann::json body(const httplib::Result& r) {
    return r ? nlohmann::json::parse(r->body, nullptr, false) : nlohmann::json();
}

// GET path's JSON when it answers 200, else null.
inline nlohmann::json getJson(httplib::Client& c, const std::string& path) {
    auto r = c.Get(path);
    return r && r->status == 200 ? body(r) : nlohmann::json();
}

// Uploads scenes/<name> (a .glb) and returns its scene id ("" and a failure if refused).
inline std::string uploadGlb(httplib::Client& c, const std::string& name) {
    auto r = c.Post("/api/v1/scenes", readText(scenePath(name)), "model/gltf-binary");
    EXPECT_TRUE(r && (r->status == 201 || r->status == 200)) << (r ? r->body : "no answer");
    return r ? body(r).value("id", "") : "";
}

inline httplib::Result postJob(httplib::Client& c, const std::string& scene, const nlohmann::json& settings,
                               const httplib::Headers& headers = {}) {
    return c.Post("/api/v1/jobs", headers, nlohmann::json{{"scene", scene}, {"settings", settings}}.dump(),
                  "application/json");
}

// A new job of scene with these settings; its id ("" and a failure unless 201).
inline std::string submit(httplib::Client& c, const std::string& scene, const nlohmann::json& settings) {
    auto r = postJob(c, scene, settings);
    EXPECT_TRUE(r && r->status == 201) << (r ? r->body : "no answer");
    return r ? body(r).value("id", "") : "";
}

inline nlohmann::json getJob(httplib::Client& c, const std::string& id) { return getJson(c, "/api/v1/jobs/" + id); }

// The job's state; "" when it cannot be read.
inline std::string jobState(httplib::Client& c, const std::string& id) {
    const nlohmann::json j = getJob(c, id);
    return j.is_object() ? j.value("state", "") : "";
}

}  // namespace pf::test
