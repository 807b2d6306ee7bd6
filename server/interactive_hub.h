// The live side of interactive jobs (issue 15; handlers/interactive.cpp), in memory
// only: the newest frame of each job (a worker posts one after every pass, the client
// long-polls for one newer than it has), double-click picks waiting for the worker's
// hit point, and when the client was last heard from. None of it is in SQLite: a frame
// is superseded within a pass, a pick within seconds, and interactive jobs are not
// checkpointed; what must survive a worker's death — the newest camera — is in the job
// row (JobRepository::setCamera). One mutex and one condition variable for all jobs:
// waiters wake on any change and re-check their own job.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pf::server {

class InteractiveHub {
public:
    using Deadline = std::chrono::steady_clock::time_point;
    using Hit = std::optional<std::array<double, 3>>;  // none: the pixel sees nothing
    struct Frame {
        uint64_t number = 0;  // 1, 2, ... per job; the client's `after`
        std::string tileSet;  // api/tile_set.h, view = its camera version
    };
    struct Pick {
        uint64_t id = 0;
        double x = 0, y = 0;  // pixel of the worker's current view (0..width, 0..height)
    };

    // The worker's newest frame replaces the one before: a client that polls slower
    // than the passes gets the newest, never a backlog.
    // Its number goes into the tile set's version field (api/tile_set.h).
    void putFrame(const std::string& jobId, std::string tileSet);
    // A frame newer than `after`, waiting until one comes or the deadline (or stop).
    std::optional<Frame> waitFrame(const std::string& jobId, uint64_t after, Deadline deadline,
                                   const std::atomic<bool>& stop);

    // Wakes the worker's camera poll: the camera changed or a pick is pending.
    void cameraChanged(const std::string& jobId);
    // The job's change count (cameras and picks), for waitChange().
    uint64_t changes(const std::string& jobId);
    // Waits until the change count passes `seen`, or the deadline; returns the count.
    uint64_t waitChange(const std::string& jobId, uint64_t seen, Deadline deadline, const std::atomic<bool>& stop);

    uint64_t addPick(const std::string& jobId, double x, double y);
    std::vector<Pick> pendingPicks(const std::string& jobId);
    // False when no such pick waits (answered already, or never asked).
    bool answerPick(const std::string& jobId, uint64_t pickId, Hit hit);
    // The worker's answer, or none when the deadline came first (the pick is dropped).
    std::optional<Hit> waitPick(const std::string& jobId, uint64_t pickId, Deadline deadline,
                                const std::atomic<bool>& stop);

    // The client was heard from (any request on the job); `moved`: it steered (camera
    // or pick), which the idle timeout counts, while any request keeps the stream open.
    void touch(const std::string& jobId, int64_t nowMs, bool moved);
    // Starts the clocks of a job the hub does not know yet (a worker serves it, the
    // server restarted): a client that never comes back ends it like one that left.
    void watch(const std::string& jobId, int64_t nowMs);
    // Jobs whose client is gone: no request for disconnectMs, or no move for idleMs.
    std::vector<std::string> idleJobs(int64_t nowMs, int64_t disconnectMs, int64_t idleMs);
    void forget(const std::string& jobId);

    // Where the worker's view starts (InteractiveView: its camera in file coordinates
    // and the scene's bounds), for the client's orbit; null until a worker said.
    void setView(const std::string& jobId, nlohmann::json view);
    nlohmann::json view(const std::string& jobId);

private:
    struct Job {
        std::optional<Frame> frame;
        uint64_t frames = 0, changes = 0, nextPick = 1;
        std::vector<Pick> pending;
        std::map<uint64_t, Hit> answers;
        int64_t seenMs = 0, movedMs = 0;
        nlohmann::json view;
    };
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::map<std::string, Job> m_jobs;
};

}  // namespace pf::server
