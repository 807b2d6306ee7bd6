// What the service tests beyond service_test.cpp share: a server child process on a
// free loopback port with a scratch data directory (its stderr kept for inspection)
// and this harness's worker token. Workers, clients, uploads and jobs are
// tests/support's (worker_process.h, http_client.h).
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
#include "support/worker_process.h"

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
    std::vector<std::string> args = {kBin + "/server/photonfarm-server",
                                     "--data",
                                     (dir / "data").string(),
                                     "--port",
                                     "0",
                                     "--port-file",
                                     (dir / "port").string(),
                                     "--worker-token",
                                     kWorkerToken,
                                     "--sweep-interval-ms",
                                     "100",
                                     "--preview-interval-ms",
                                     "100"};
    args.insert(args.end(), flags.begin(), flags.end());
    ServerProcess s;
    s.child = std::make_unique<Child>(args, dir / "server.log", env);
    s.dataDir = dir / "data";
    EXPECT_TRUE(waitFor([&] { return std::filesystem::exists(dir / "port"); }, 20s)) << s.child->log();
    s.url = std::string(https ? "https" : "http") + "://127.0.0.1:" + std::to_string(std::stoi(readText(dir / "port")));
    return s;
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
