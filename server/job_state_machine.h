// The job lifecycle, and the only code that changes a job's state:
//
//   queued ──lease──▶ leased ──first heartbeat──▶ running ──result──▶ done
//     ▲                 │                           │
//     └──lease expired / failed (failures < retry limit)──┘──▶ failed (at the limit)
//   queued | leased | running ──cancel──▶ cancelled
//
// Every method is one SQLite transaction that also appends the job's events, so a
// killed server restarts with every job where it was and its event stream intact.
// Expiry is judged against the injected Clock (STYLE.md rules 12, 13).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clock.h"
#include "store/database.h"

namespace pf::server {

struct JobRecord {
    std::string id, sceneId, name, state;
    std::string owner;  // the client that created it (trust)
    int priority = 0;
    nlohmann::json settings;
    int passesDone = 0, passesTotal = 0, checkpointPasses = 0, failures = 0;
    std::optional<double> errorEstimate;
    std::string errorMessage, workerId;
    bool hasPreview = false, hasResult = false;
    int64_t createdMs = 0, updatedMs = 0;
    std::optional<int64_t> startedMs, finishedMs;
    bool terminal() const { return state == "done" || state == "failed" || state == "cancelled"; }
};

struct LeaseRecord {
    std::string id, jobId, workerId, state;
    int startPass = 0;
    int64_t createdMs = 0, expiresMs = 0;
};

struct EventRecord {
    int64_t id = 0;
    std::string type;
    nlohmann::json data;
};

// How a worker's call about a lease is answered.
enum class LeaseStatus {
    kOk,
    kUnknown,    // no such lease (or its job was deleted): 404
    kExpired,    // it ran out and the job went back to the queue: 410
    kMovedOn,    // released, done or failed: 409
    kCancelled,  // the job was cancelled: heartbeat answers {"cancel": true}
};

struct NewJob {
    std::string sceneId, name;
    int priority = 0;
    nlohmann::json settings;  // already validated by RenderSettings::fromJson
    int passesTotal = 0;
    std::string idempotencyKey;  // empty: none
    std::string owner = "default";
    // Checked in the creating transaction (0: no limit): JobLimitError past either.
    int maxActiveForOwner = 0;  // queued + leased + running jobs of this owner
    int maxQueued = 0;          // queued jobs of every owner
};

// create() refused a job over a limit of NewJob; queueFull: maxQueued, else the owner's.
struct JobLimitError : std::runtime_error {
    JobLimitError(bool full, int n) : std::runtime_error("job limit"), queueFull(full), limit(n) {}
    bool queueFull;
    int limit;
};

class JobStateMachine {
public:
    struct Options {
        int64_t leaseMs = 30'000;  // a lease lives this long after each heartbeat
        int retryLimit = 3;        // failures (or expiries) before a job fails
    };

    JobStateMachine(Database& db, const Clock& clock, Options options);

    // A new queued job; with an idempotency key seen before, that job and false.
    std::pair<JobRecord, bool> create(const NewJob& job);
    std::optional<JobRecord> job(const std::string& id);
    // owner empty: every owner's jobs.
    std::vector<JobRecord> list(const std::string& state, int limit, int offset, const std::string& owner = "");

    // The best queued job (highest priority, then oldest) leased to the worker.
    std::optional<std::pair<LeaseRecord, JobRecord>> leaseNext(const std::string& workerId);
    std::optional<LeaseRecord> lease(const std::string& id);
    // Checks a lease without changing it (for uploads); jobId is filled when kOk.
    LeaseStatus check(const std::string& leaseId, std::string* jobId = nullptr);
    LeaseStatus heartbeat(const std::string& leaseId, int passes, std::optional<double> errorEstimate);
    LeaseStatus recordCheckpoint(const std::string& leaseId, int passes);
    LeaseStatus recordPreview(const std::string& leaseId);
    LeaseStatus complete(const std::string& leaseId, int passes, std::optional<double> errorEstimate);
    LeaseStatus fail(const std::string& leaseId, const std::string& message);

    enum class CancelResult { kCancelled, kNotFound, kAlreadyFinal };
    CancelResult cancel(const std::string& jobId);
    bool remove(const std::string& jobId);  // cancels first when it is still live
    int sweep();                            // expired leases → queued; returns how many

    std::vector<EventRecord> eventsAfter(const std::string& jobId, int64_t afterId, int limit = 500);
    std::map<std::string, int> countByState();
    int activeLeases();

    static const std::vector<std::string>& states();

private:
    void addEvent(const std::string& jobId, const std::string& type, const nlohmann::json& data);
    void setState(const JobRecord& job, const std::string& state, const nlohmann::json& extra = {});
    LeaseStatus checkLocked(const std::string& leaseId, LeaseRecord* lease);
    void expireLocked(const LeaseRecord& lease);
    void failLocked(const std::string& jobId, const std::string& message);

    Database& m_db;
    const Clock& m_clock;
    Options m_options;
};

}  // namespace pf::server
