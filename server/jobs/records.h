// The records of the job store: jobs, batches, leases, events, and what creates them.
// States are enums (api::JobState, api::BatchState, LeaseState); their names are
// spelled only where they cross a boundary: SQL in jobs/job_repository.cpp, JSON in
// the handlers (api::toString).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/states.h"
#include "jobs/transitions.h"

namespace pf::server {

struct JobRecord {
    std::string id, sceneId, name;
    JobState state = JobState::kQueued;
    std::string owner;  // the client that created it (trust)
    int priority = 0;
    nlohmann::json settings;
    int passesDone = 0, passesTotal = 0, checkpointPasses = 0, failures = 0;
    std::optional<double> errorEstimate;
    std::string errorMessage, workerId;
    bool hasPreview = false, hasResult = false;
    int64_t createdMs = 0, updatedMs = 0;
    std::optional<int64_t> startedMs, finishedMs;
    std::string batchId;        // empty: not part of a batch
    std::optional<int> frame;   // its frame index in the batch
    nlohmann::json labels = nlohmann::json::object();
    // Interactive preview (issue 15; handlers/interactive.cpp): the client steers the
    // camera; the newest camera (CameraUpdate JSON, null until the first move) and how
    // many moves made it, so a worker taking over starts from the last one.
    bool interactive = false;
    nlohmann::json camera;
    int cameraVersion = 0;
    bool terminal() const { return api::isFinished(state); }
};

struct LeaseRecord {
    std::string id, jobId, workerId;
    LeaseState state = LeaseState::kActive;
    int startPass = 0;
    int64_t createdMs = 0, expiresMs = 0;
};

struct EventRecord {
    int64_t id = 0;
    std::string type;
    nlohmann::json data;
};

struct NewJob {
    std::string sceneId, name;
    int priority = 0;
    nlohmann::json settings;  // already validated by RenderSettings::fromJson
    int passesTotal = 0;
    std::string idempotencyKey;  // empty: none
    nlohmann::json labels = nlohmann::json::object();  // already validated (labels.h)
    std::string batchId;         // set by createBatch
    std::optional<int> frame;
    std::string owner = "default";
    bool interactive = false;
    // Checked in the creating transaction (0: no limit): JobLimitError past either.
    int maxActiveForOwner = 0;  // queued + leased + running jobs of this owner
    int maxQueued = 0;          // queued jobs of every owner
};

// create() or createBatch() refused over a limit; queueFull: maxQueued, else the owner's.
struct JobLimitError : std::runtime_error {
    JobLimitError(bool full, int n) : std::runtime_error("job limit"), queueFull(full), limit(n) {}
    bool queueFull;
    int limit;
};

struct BatchRecord {
    std::string id, sceneId, name;
    int priority = 0;
    nlohmann::json labels = nlohmann::json::object(), settings = nlohmann::json::object();
    int frames = 0;
    std::optional<int64_t> cancelledMs;
    int64_t createdMs = 0;
    std::string owner = "default";
};

// What a batch's jobs add up to.
struct BatchSummary {
    BatchState state = BatchState::kQueued;
    std::map<JobState, int> counts;  // by job state, every state present
    int64_t passesDone = 0, passesTotal = 0;
    std::optional<int64_t> startedMs, finishedMs;  // first job started, last one finished (when all are)
    double progress() const { return passesTotal > 0 ? double(passesDone) / double(passesTotal) : 0.0; }
};

struct NewBatch {
    std::string sceneId, name;
    int priority = 0;
    nlohmann::json labels = nlohmann::json::object();
    nlohmann::json settings = nlohmann::json::object();  // the request's, before the frames' overrides
    // One per frame, in frame order: validated settings (RenderSettings::toJson) and passes.
    std::vector<std::pair<nlohmann::json, int>> frames;
    std::string idempotencyKey;
    std::string owner = "default";
    int maxActiveForOwner = 0, maxQueued = 0;  // as NewJob's, counting every frame
};

struct JobFilter {
    std::optional<JobState> state;                            // none: any
    std::string batchId;                                      // empty: any
    std::vector<std::pair<std::string, std::string>> labels;  // every one must match
    std::string owner;                                        // empty: every owner's
};

}  // namespace pf::server
