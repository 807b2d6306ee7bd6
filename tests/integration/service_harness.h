// What the service tests beyond service_test.cpp share: a server child process on a
// free loopback port with a scratch data directory (its stderr kept for inspection),
// worker child processes, HTTP(S) clients with a token, and waiting.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "support/child_process.h"
#include "support/http_client.h"
#include "support/test_paths.h"

namespace pf::test {

using namespace std::chrono_literals;
inline const std::string kBin = PHOTONFARM_BINARY_DIR;
inline const std::string kWorkerToken = "worker-secret-7f3a";

// photonfarm-server on a free port of 127.0.0.1 with its own data directory.
struct ServerProcess {
    std::unique_ptr<Child> child;
    std::string url;
    std::filesystem::path dataDir;
    std::string log() const { return child->log(); }
};

inline ServerProcess startServer(const std::filesystem::path& dir, std::vector<std::string> flags,
                                 const std::vector<std::string>& env = {}, bool https = false) {
    std::filesystem::remove(dir / "port");
    std::vector<std::string> args = {kBin + "/server/photonfarm-server", "--data", (dir / "data").string(), "--port", "0",
                                     "--port-file", (dir / "port").string(), "--worker-token", kWorkerToken,
                                     "--sweep-interval-ms", "100", "--preview-interval-ms", "100"};
    args.insert(args.end(), flags.begin(), flags.end());
    ServerProcess s;
    s.child = std::make_unique<Child>(args, dir / "server.log", env);
    s.dataDir = dir / "data";
    EXPECT_TRUE(waitFor([&] { return std::filesystem::exists(dir / "port"); }, 20s)) << s.child->log();
    s.url = std::string(https ? "https" : "http") + "://127.0.0.1:" + std::to_string(std::stoi(readText(dir / "port")));
    return s;
}

inline std::unique_ptr<Child> startWorker(const std::string& url, const std::filesystem::path& dir,
                                          const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {kBin + "/worker/photonfarm", "worker", "--server", url, "--token", kWorkerToken,
                                     "--name", name, "--cache-dir", (dir / ("cache-" + name)).string(),
                                     "--poll-seconds", "1", "--preview-every", "0.2"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Child>(args, dir / (name + ".log"));
}

inline nlohmann::json body(const httplib::Result& r) {
    return r ? nlohmann::json::parse(r->body, nullptr, false) : nlohmann::json();
}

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

inline std::string submit(httplib::Client& c, const std::string& scene, const nlohmann::json& settings) {
    auto r = postJob(c, scene, settings);
    EXPECT_TRUE(r && r->status == 201) << (r ? r->body : "no answer");
    return r ? body(r).value("id", "") : "";
}

inline std::string jobState(httplib::Client& c, const std::string& id) {
    auto j = body(c.Get(("/api/v1/jobs/" + id).c_str()));
    return j.is_object() ? j.value("state", "") : "";
}

// Status and error code of an answer, for one-line expectations.
inline std::string statusAndCode(const httplib::Result& r) {
    if (!r) return "no answer (" + httplib::to_string(r.error()) + ")";
    auto j = body(r);
    const bool error = r->status >= 400 && j.is_object() && j.contains("error") && j["error"].is_object();
    const std::string code = error ? j["error"].value("code", "") : "";
    return std::to_string(r->status) + (code.empty() ? "" : " " + code);
}

}  // namespace pf::test
