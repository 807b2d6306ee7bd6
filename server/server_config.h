// Everything the server is configured with: from flags and environment in main.cpp,
// set directly by tests. Limits are explicit here, not cpp-httplib's defaults.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pf::server {

struct ServerConfig {
    std::filesystem::path dataDir = "data";
    std::string host = "127.0.0.1";
    int port = 8080;  // 0: any free port (tests)

    // The browser client's static files (web/), served at "/"; empty: none. Only files
    // under this folder are reachable (cpp-httplib refuses ".." segments).
    std::filesystem::path webDir;

    // Bearer tokens; a client token cannot act as a worker and the other way round.
    std::vector<std::string> clientTokens, workerTokens;
    bool noAuth = false;  // only with --no-auth: every route open, for local demos

    // HTTP limits (STYLE.md rule 10).
    size_t maxUploadBytes = 64u << 20;  // any request body
    int readTimeoutSeconds = 10;
    int writeTimeoutSeconds = 10;
    int threads = 16;
    int maxLongPollSeconds = 30;

    // Job limits beyond the settings schema: 422 when exceeded.
    int maxWidth = 4096, maxHeight = 4096;
    int maxPasses = 100000;
    int maxPhotons = 1 << 22;
    double maxTimeLimit = 86400;
    int maxBatchFrames = 10000;  // frames (jobs) one batch may have

    // Leasing.
    int64_t leaseMs = 30'000;
    int retryLimit = 3;
    int workerFailureLimit = 3;       // failed leases in a row before a worker is quarantined
    int64_t quarantineMs = 600'000;   // the quarantine's cool-down
    int sweepIntervalMs = 1000;
    int previewMinIntervalMs = 250;  // faster previews from one lease get 429
};

}  // namespace pf::server
