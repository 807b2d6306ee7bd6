// The configuration of an in-process test server (server/server_config.h): a scratch
// data directory, any free port, one client and one worker token, a fast sweeper and
// small uploads. Each suite sets what it needs on top (lease time, threads, ...).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "server/server_config.h"

namespace pf::test {

inline server::ServerConfig serverConfig(const std::filesystem::path& dir, const std::string& clientToken,
                                         const std::string& workerToken) {
    server::ServerConfig c;
    c.dataDir = dir / "data";
    c.port = 0;
    c.clientTokens = {{"default", clientToken}};
    c.workerTokens = {{"default", workerToken}};
    c.sweepIntervalMs = 100;
    c.maxUploadBytes = 1 << 20;
    return c;
}

// What the service suites tune on top: how long a lease lives, how often one lease
// may send a preview or tiles, and the request threads.
struct ServerTuning {
    int64_t leaseMs = 30'000;
    int previewMinIntervalMs = 250;
    int threads = 32;
};

inline server::ServerConfig serverConfig(const std::filesystem::path& dir, const std::string& clientToken,
                                         const std::string& workerToken, const ServerTuning& tuning) {
    server::ServerConfig c = serverConfig(dir, clientToken, workerToken);
    c.leaseMs = tuning.leaseMs;
    c.previewMinIntervalMs = tuning.previewMinIntervalMs;
    c.threads = tuning.threads;
    return c;
}

}  // namespace pf::test
