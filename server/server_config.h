// Everything the server is configured with: from flags and environment in main.cpp,
// set directly by tests. Limits are explicit here, not cpp-httplib's defaults.
#pragma once

#include <algorithm>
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
    // Each client token belongs to a named client that owns the jobs and scenes it
    // creates; an admin token is a client that reads and acts on every client's jobs.
    // Each worker token belongs to a named worker group: the workers registered with
    // it, which reach only their own leases and those leases' scenes; the admin may
    // revoke a group's tokens (worker_tokens.h).
    struct NamedToken {
        std::string name, token;
    };
    using ClientToken = NamedToken;
    using WorkerToken = NamedToken;
    std::vector<ClientToken> clientTokens;
    std::vector<WorkerToken> workerTokens;
    std::string adminToken;  // empty: none
    bool noAuth = false;     // only with --no-auth: every route open, for local demos

    // Trust limits: 429 past the active jobs (queued + leased + running) of one client,
    // 503 past the queued jobs of all; both answer Retry-After.
    int maxActiveJobsPerClient = 20000;  // a batch counts all its frames
    int maxQueuedJobs = 100000;
    // Scene uploads as a zip or a file set (multipart): what they may unpack to.
    size_t maxUnpackedBytes = 256u << 20;
    int maxUploadEntries = 1000;
    int maxCompressionRatio = 200;  // per zip entry, uncompressed : compressed
    // Slow clients: a whole request (headers and body) must arrive within this many
    // seconds, and one peer address may hold at most this many connections at once.
    int requestDeadlineSeconds = 30;
    int maxConnectionsPerPeer = 16;  // 0: off (behind an ingress every peer is the ingress)
    // Graceful shutdown: after SIGTERM, new work is refused with 503 for this long
    // (load balancers move away) before the listener closes.
    double drainSeconds = 0;
    // TLS (both or neither): cpp-httplib's OpenSSL server.
    std::filesystem::path tlsCert, tlsKey;

    // HTTP limits (STYLE.md rule 10).
    size_t maxUploadBytes = 64u << 20;  // any request body
    int readTimeoutSeconds = 10;
    int writeTimeoutSeconds = 10;
    int threads = 32;  // more than one peer's connection cap, so one peer cannot take them all
    int maxLongPollSeconds = 30;

    // Job limits beyond the settings schema: 422 when exceeded.
    int maxWidth = 4096, maxHeight = 4096;
    int maxPasses = 100000;
    int maxPhotons = 1 << 22;
    double maxTimeLimit = 86400;
    int maxBatchFrames = 10000;  // frames (jobs) one batch may have
    // The device memory of the smallest worker (--device-memory-mb): a job whose plan
    // (api/device_memory.h) needs more is refused with 422. 0: not checked.
    size_t deviceMemoryBytes = 0;

    // Leasing.
    int64_t leaseMs = 30'000;
    int retryLimit = 3;
    int workerFailureLimit = 3;       // failed leases in a row before a worker is quarantined
    int64_t quarantineMs = 600'000;   // the quarantine's cool-down
    int sweepIntervalMs = 1000;
    // A busy store (another connection holds SQLite's lock): how long one statement is
    // retried before the request gets 503 store_busy (store/busy_retry.h).
    int storeBusyWaitMs = 5000;
    int previewMinIntervalMs = 250;  // faster previews from one lease get 429
    // Interactive jobs (issue 15) end after this long without a camera move or pick, or
    // min(this, 15 s) without any request of their client (its frame poll stopped: the
    // tab closed); then they are cancelled and their worker is free.
    int64_t interactiveIdleMs = 300'000;
    int64_t interactiveDisconnectMs() const { return std::min<int64_t>(interactiveIdleMs, 15'000); }
};

}  // namespace pf::server
