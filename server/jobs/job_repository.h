// The job store's SQL, all of it: jobs, batches, leases, events and the workers'
// failure counts, read out of SQLite into records (records.h) and written back. No
// lifecycle decision is made here (transitions.h decides, JobStateMachine asks and
// then calls these) and no transaction is opened: each write is one statement or a
// fixed few, run inside the transaction JobStateMachine holds (the store's mutex is
// recursive, so the reads lock it on their own too).
//
// States cross into SQL here and nowhere else: api::JobState as its wire name in
// jobs.state, LeaseState in leases.state, and a job state as the batch column
// n_<state>. A name in the file that no enum knows is a StoreError, never a default.
// The implementation: jobs and events in job_repository.cpp, batches in
// job_repository_batches.cpp, leases, fair leasing and workers in
// job_repository_leases.cpp; the rows and the enums' SQL names in job_rows.*.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/events.h"
#include "jobs/records.h"
#include "store/database.h"

namespace pf::server {

class JobRepository {
public:
    explicit JobRepository(Database& db);

    // ---- Jobs ----
    std::optional<JobRecord> job(const std::string& id);
    std::vector<JobRecord> list(const JobFilter& filter, int limit, int offset);  // newest first
    std::vector<JobRecord> batchJobs(const std::string& batchId);  // in frame order
    // The batch's queued, leased and running jobs, in frame order.
    std::vector<JobRecord> liveBatchJobs(const std::string& batchId);
    std::vector<std::string> batchJobIds(const std::string& batchId);
    std::map<JobState, int> countByState();  // every state present
    int countQueued();                                   // every owner's
    int countLive(const std::string& owner);             // queued, leased or running
    // Inserts a queued job (its seq after every other job's) and returns nothing; the
    // caller made the id (store/ids.h).
    void insertJob(const std::string& id, const NewJob& job, int64_t nowMs);
    // Sets state and updated_ms; finished_ms to now when the state is final; started_ms
    // to now the first time it is running.
    void setJobState(const std::string& jobId, JobState state, int64_t nowMs);
    void setJobWorker(const std::string& jobId, const std::string& workerId);
    // A pass report: passes done, the error estimate (none: NULL) and updated_ms.
    void recordProgress(const std::string& jobId, int passes, std::optional<double> errorEstimate, int64_t nowMs);
    void recordCheckpoint(const std::string& jobId, int passes);
    // An interactive job's newest camera (the older one is overwritten: coalesced);
    // returns its version, one more than before.
    int setCamera(const std::string& jobId, const nlohmann::json& camera, int64_t nowMs);
    void markPreview(const std::string& jobId);
    // The result is stored: has_result, and the final passes and error estimate.
    void recordResult(const std::string& jobId, int passes, std::optional<double> errorEstimate);
    // A lost lease: the failures so far, why, and no worker.
    void recordFailure(const std::string& jobId, int failures, const std::string& message);
    // Deletes the job with its leases and events.
    void deleteJob(const std::string& jobId);
    // The id of the job or batch made with this idempotency key; none for "".
    std::optional<std::string> jobIdByIdempotencyKey(const std::string& key);
    std::optional<std::string> batchIdByIdempotencyKey(const std::string& key);

    // ---- Batches ----
    std::optional<BatchRecord> batch(const std::string& id);
    std::vector<BatchRecord> listBatches(int limit, int offset, const std::string& owner = "");  // owner empty: all
    // Inserts the batch row, its frames counted but no job yet (insertJob them).
    void insertBatch(const std::string& id, const NewBatch& batch, int64_t nowMs);
    // The batch's sums (batches.n_*, passes_done) kept in step with its jobs: count
    // jobs more (or fewer) in state, passes more done.
    void addToBatch(const std::string& batchId, JobState state, int count, int64_t passes);
    void addToBatchPassesTotal(const std::string& batchId, int64_t passes);
    // One frame moved from one state to another: the counts, passesDelta, and the
    // batch's started_ms (first frame running) and finished_ms (latest final frame).
    void moveBatchFrame(const std::string& batchId, JobState from, JobState to, int64_t passesDelta, int64_t nowMs);
    void setBatchCancelled(const std::string& batchId, int64_t nowMs);
    // Deletes the batch, its jobs, their leases and events, and the batch's events.
    void deleteBatch(const std::string& batchId);
    // From the sums batches keeps (O(1)); every state present, zeros for no batch.
    BatchSummary batchSummary(const std::string& batchId);
    // The same recounted from the batch's jobs (O(frames)): what the sums must equal.
    BatchSummary recountedBatchSummary(const std::string& batchId);

    // ---- Leases ----
    std::optional<LeaseRecord> lease(const std::string& id);
    int activeLeases();
    std::vector<LeaseRecord> activeLeaseList();
    // Active leases whose expiry is at or before nowMs.
    std::vector<LeaseRecord> expiredLeases(int64_t nowMs);
    void insertLease(const LeaseRecord& lease);
    void setLeaseState(const std::string& leaseId, LeaseState state);
    void setLeaseExpiry(const std::string& leaseId, int64_t expiresMs);
    // Every active lease of the job becomes cancelled.
    void cancelActiveLeases(const std::string& jobId);

    // ---- Fair leasing (jobs/scheduler.h decides; these are its queries) ----
    std::optional<int> topQueuedPriority();
    // The oldest queued job at this priority outside any batch: its id and seq.
    std::optional<std::pair<std::string, int64_t>> oldestQueuedLoneJob(int priority);
    // The first batch id after `after` (by id; "" is before every id) with a queued job
    // at this priority.
    std::optional<std::string> nextQueuedBatch(int priority, const std::string& after);
    // The batch's oldest queued job at this priority: its id and seq.
    std::optional<std::pair<std::string, int64_t>> oldestQueuedBatchJob(int priority, const std::string& batchId);
    int activeBatchJobs(const std::string& batchId);  // leased or running

    // ---- Events ----
    // Appends one event to the stream of a job or batch (jobId is either id).
    void addEvent(const std::string& jobId, api::EventType type, const nlohmann::json& data, int64_t nowMs);
    std::vector<EventRecord> eventsAfter(const std::string& jobId, int64_t afterId, int limit = 500);

    // ---- Workers' lease failures (the rest of a worker is store/catalog.h) ----
    // Until when the worker is quarantined; none when it is not (or no longer, at nowMs).
    std::optional<int64_t> quarantinedUntil(const std::string& workerId, int64_t nowMs);
    // One more failed lease, and one more in a row; at `limit` in a row (and on every
    // failure after it) quarantined until `until`.
    void recordWorkerFailure(const std::string& workerId, int limit, int64_t until);
    void recordWorkerSuccess(const std::string& workerId);  // the failures in a row: 0
    void recordWorkerSeen(const std::string& workerId, int64_t nowMs);
    // Lifts a quarantine and the failures in a row; false: no such worker.
    bool enableWorker(const std::string& workerId);

    // ---- Worker groups (the scope of worker tokens; the rest is server/worker_tokens.h) ----
    // The active leases held by workers of the group.
    std::vector<LeaseRecord> activeGroupLeases(const std::string& group);
    // Whether a worker of the group holds an active lease, unexpired at nowMs, on a job of the scene.
    bool groupLeasesScene(const std::string& group, const std::string& sceneId, int64_t nowMs);
    // Remembers a revoked token by its fingerprint (hex SHA-256); the same one again is a no-op.
    void addTokenRevocation(const std::string& fingerprint, const std::string& group, int64_t nowMs);
    std::vector<std::string> revokedTokenFingerprints();

private:
    Database& m_db;
};

}  // namespace pf::server
