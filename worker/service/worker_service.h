// `photonfarm worker`: pulls jobs from a photonfarm server and renders them.
//
//   register (EGL device, GL renderer, software?) → long-poll for a lease → fetch the
//   scene (cached by hash) → restore the lease's checkpoint, if any → per pass:
//   heartbeat (progress; stop when told to cancel or the lease is gone), the tiles that
//   changed and a preview PNG (each rate-limited, backing off on 429), a checkpoint
//   every N seconds → every tile not yet delivered as it ends → the result.
//
// The server being away is normal: every call has a deadline and retries with
// exponential backoff, and rendering continues while heartbeats fail — until nothing
// has been confirmed for longer than the lease: then the job pauses until the server
// answers whether the lease still lives (LeaseKeeper). Render errors are reported with
// /fail so the job is retried elsewhere.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>

namespace pf::service {

struct WorkerOptions {
    std::string serverUrl;
    std::string token;
    std::string caCertFile;  // PEM CA certificates for an https:// server; empty: the system's
    std::string name;
    bool requireGpu = false;
    int eglDevice = -1;
    double checkpointEverySeconds = 30;  // 0: after every pass
    double previewEverySeconds = 0.5;    // previews and tiles
    int tileSize = 64;                   // progressive tiles: T×T pixels
    double tileThreshold = 0.01;         // skip a tile that changed less (tile_change.comp)
    int pollSeconds = 10;                // long-poll wait per lease request
    int maxJobs = 0;                     // exit after this many jobs; 0: never
    std::filesystem::path cacheDir;
};

// The EGL context, the registration and the renderer around WorkerLoop
// (worker_loop.h), which holds the loop's states, heartbeats and back-offs.
class WorkerService {
public:
    explicit WorkerService(WorkerOptions options);
    // Runs until stop() (or SIGTERM through worker_command.cpp) or maxJobs; returns the
    // exit code.
    int run();
    void stop() { m_stop = true; }

private:
    WorkerOptions m_options;
    std::atomic<bool> m_stop{false};
};

}  // namespace pf::service
