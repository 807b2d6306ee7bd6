// `photonfarm worker`: pulls jobs from a photonfarm server and renders them.
//
//   register (EGL device, GL renderer, software?) → long-poll for a lease → fetch the
//   scene (cached by hash) → restore the lease's checkpoint, if any → per pass:
//   heartbeat (progress; stop when told to cancel or the lease is gone), a preview PNG
//   (rate-limited, backing off on 429), a checkpoint every N seconds → the result.
//
// The server being away is normal: every call retries with exponential backoff, and
// rendering continues while heartbeats fail, until the server answers that the lease
// ended. Render errors are reported with /fail so the job is retried elsewhere.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace pf::service {

struct WorkerOptions {
    std::string serverUrl;
    std::string token;
    std::string caCertFile;  // PEM CA certificates for an https:// server; empty: the system's
    std::string name;
    bool requireGpu = false;
    int eglDevice = -1;
    double checkpointEverySeconds = 30;  // 0: after every pass
    double previewEverySeconds = 0.5;
    int pollSeconds = 10;                // long-poll wait per lease request
    int maxJobs = 0;                     // exit after this many jobs; 0: never
    std::filesystem::path cacheDir;
};

class WorkerService {
public:
    explicit WorkerService(WorkerOptions options);
    // Runs until stop() (or SIGTERM through worker_command.cpp) or maxJobs; returns the
    // exit code.
    int run();
    void stop() { m_stop = true; }

private:
    struct Lease;
    bool registerWithServer(class ServerClient& client, const nlohmann::json& registration);
    void runLease(class ServerClient& client, const nlohmann::json& lease);
    std::string sceneBytes(class ServerClient& client, const nlohmann::json& scene);
    void backoff(int& delayMs);

    WorkerOptions m_options;
    std::string m_workerId;
    std::atomic<bool> m_stop{false};
};

}  // namespace pf::service
