// The worker's lease loop as an explicit state machine, free of GL and of real time:
// it talks to the server through api::WorkerApi and waits on a Clock, so that
// tests/unit/service drives it against a fake server with a ManualClock.
//
//   kRegistering ──201──▶ kPolling ──200 lease──▶ kRunning ──job ends──▶ kPolling
//        │  ▲ other: back off   │ 204: poll again
//        │  └────── 422 ────────┤ (the server forgot us: register again)
//        │                      ├─ 403 worker_quarantined ─▶ kQuarantined ─wait─▶ kPolling
//        │                      ├─ other: back off, poll again
//        └─ 401/403 ──▶ kFailed ◀┘ 401/403
//   any state, stop() or maxJobs reached ──▶ kStopped
//
// next() is the pure transition; run() makes each state's call and follows it. While a
// lease runs, LeaseKeeper keeps it alive with heartbeats (worker_service.h explains
// what the server being away does to a lease).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "api/client/server_client.h"
#include "api/worker_protocol.h"
#include "common/clock.h"

namespace pf::service {

enum class WorkerState { kRegistering, kPolling, kRunning, kQuarantined, kBackingOff, kStopped, kFailed };
std::string_view toString(WorkerState s);

// The lease ended on the server's side (cancelled, expired, moved on, deleted) or the
// worker gave it up. status: the HTTP status that said so, 0 when none did.
class LeaseEnded : public std::runtime_error {
public:
    explicit LeaseEnded(const std::string& why, int status = 0) : std::runtime_error(why), m_status(status) {}
    int status() const { return m_status; }

private:
    int m_status;
};

// The delays of the loop's back-offs, reset by a successful call.
struct LoopDelays {
    int registerMs = 250;     // between registration attempts, doubling to 10 s
    int backoffMs = 250;      // after a failed lease request, doubling to 10 s
    int quarantineMs = 1000;  // between asks while quarantined, doubling to 30 s
};

// kBackingOff and kQuarantined wait waitMs, then poll again.
struct Transition {
    WorkerState next = WorkerState::kPolling;
    int64_t waitMs = 0;
};

// The state after `state` made its call and got `reply` (nowMs: wall time, for a
// quarantine's end). Updates delays. Pure: no I/O, no clock.
Transition next(WorkerState state, const api::Reply& reply, LoopDelays& delays, int64_t nowMs);

// Waits ms milliseconds on clock in steps of 50 ms, returning early once stop is set.
void waitUnlessStopped(const Clock& clock, const std::atomic<bool>& stop, int64_t ms);
// Waits delayMs and doubles it, up to capMs.
void backoff(const Clock& clock, const std::atomic<bool>& stop, int& delayMs, int capMs = 10'000);

// A lease's heartbeats: progress (and the pass's time and photon rate, for the server's
// metrics) out, cancellation in. A failed heartbeat is not the end: rendering goes on
// while the server is briefly away. But once nothing has been confirmed for longer
// than the lease, the server has surely expired it and given the job to another
// worker, so rendering more is waste: keep() pauses and asks until the server answers
// — 404/409/410 end the lease (LeaseEnded), 200 means the lease lived after all — or
// gives the lease up after max(30 s, 10 leases) without an answer.
class LeaseKeeper {
public:
    LeaseKeeper(api::WorkerApi& api, const Clock& clock, const std::atomic<bool>& stop, std::string leaseId,
                std::string jobId, double leaseSeconds);
    // Throws LeaseEnded when the lease is over; otherwise the heartbeat's reply (200, or
    // a failure that is tolerated for now).
    api::Reply keep(const api::Heartbeat& pass);
    const std::string& leaseId() const { return m_leaseId; }
    const std::string& jobId() const { return m_jobId; }
    double leaseSeconds() const { return m_leaseSeconds; }

private:
    double secondsSinceConfirmed() const { return double(m_clock.nowMs() - m_confirmedMs) / 1000.0; }
    void throwIfEnded(const api::Reply& r) const;

    api::WorkerApi& m_api;
    const Clock& m_clock;
    const std::atomic<bool>& m_stop;
    std::string m_leaseId, m_jobId;
    double m_leaseSeconds;
    int64_t m_confirmedMs;
};

// A heartbeat call answered at once must not outlast the lease it keeps alive.
double callSecondsFor(double leaseSeconds);

// What runs one lease (worker_service.cpp: load, render, upload). Throws LeaseEnded
// when the lease ended, anything else when the job failed.
class LeaseRunner {
public:
    virtual ~LeaseRunner() = default;
    virtual void run(const api::Lease& lease, LeaseKeeper& keeper) = 0;
};

struct LoopOptions {
    std::string serverUrl;  // for log lines
    int pollSeconds = 10;
    int maxJobs = 0;  // 0: never stop
};

class WorkerLoop {
public:
    WorkerLoop(api::WorkerApi& api, const Clock& wallClock, const Clock& steadyClock, const std::atomic<bool>& stop,
               LoopOptions options);
    // Runs until stop, maxJobs, or a refusal; returns the exit code (0, or 1 when the
    // server refused the worker).
    int run(const api::WorkerRegistration& registration, LeaseRunner& runner);
    WorkerState state() const { return m_state; }
    const std::string& workerId() const { return m_workerId; }
    int jobs() const { return m_jobs; }

private:
    void runLease(const api::Reply& reply, LeaseRunner& runner);

    api::WorkerApi& m_api;
    const Clock& m_wall;
    const Clock& m_steady;
    const std::atomic<bool>& m_stop;
    LoopOptions m_options;
    WorkerState m_state = WorkerState::kRegistering;
    std::string m_workerId;
    int m_jobs = 0;
};

// The lease's scene: from the cache (by hash) or downloaded (retried while the server
// is away; a 4xx ends the lease). Checks the bytes against the hash.
std::string sceneBytes(api::WorkerApi& api, const Clock& clock, const std::atomic<bool>& stop,
                       const std::filesystem::path& cacheDir, const api::Lease::Scene& scene);

}  // namespace pf::service
