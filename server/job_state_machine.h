// The job store's one writer of job states. It orchestrates three parts and holds no
// SQL itself: which state follows which is decided by the pure functions of
// jobs/transitions.h (the lifecycle diagram is there); every read and write of SQLite
// is jobs/job_repository.h; which job the next lease goes to is jobs/scheduler.h (fair
// leasing). This class opens the transactions and, in each, asks the transitions what
// follows, has the repository store it and appends the events:
//
// Every change is one SQLite transaction that also appends the job's events, so a
// killed server restarts with every job where it was and its event stream intact.
// Expiry is judged against the injected Clock (STYLE.md rules 12, 13).
//
// A batch is a group of jobs, one per frame, created in one transaction; a frame's
// state change also appends "frame" and "progress" events under the batch id (and
// each pass a "progress" event), so a batch has an event stream like a job. Leasing is
// fair (leaseNext): priority first,
// then the group (a batch, or a job on its own) with the fewest active leases, then
// age. A worker whose leases fail workerFailureLimit times in a row is quarantined
// for quarantineMs.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/events.h"
#include "api/states.h"
#include "common/clock.h"
#include "jobs/job_repository.h"
#include "jobs/records.h"
#include "jobs/scheduler.h"
#include "jobs/transitions.h"
#include "store/database.h"

namespace pf::server {

class JobStateMachine {
public:
    struct Options {
        int64_t leaseMs = 30'000;  // a lease lives this long after each heartbeat
        int retryLimit = 3;        // failures (or expiries) before a job fails
        int workerFailureLimit = 3;       // failed leases in a row before a worker is quarantined
        int64_t quarantineMs = 600'000;   // how long a quarantine lasts
    };

    JobStateMachine(Database& db, const Clock& clock, Options options);

    // A new queued job; with an idempotency key seen before, that job and false.
    std::pair<JobRecord, bool> create(const NewJob& job);
    std::optional<JobRecord> job(const std::string& id) { return m_repo.job(id); }
    // state none: any; owner empty: every owner's jobs.
    std::vector<JobRecord> list(std::optional<JobState> state, int limit, int offset, const std::string& owner = "") {
        return m_repo.list({state, "", {}, owner}, limit, offset);
    }
    std::vector<JobRecord> list(const JobFilter& filter, int limit, int offset) {
        return m_repo.list(filter, limit, offset);
    }

    // A new batch and its jobs (frame i is job i), or with an idempotency key seen
    // before, that batch and false.
    std::pair<BatchRecord, bool> createBatch(const NewBatch& batch);
    std::optional<BatchRecord> batch(const std::string& id) { return m_repo.batch(id); }
    std::vector<BatchRecord> listBatches(int limit, int offset, const std::string& owner = "") {  // owner empty: all
        return m_repo.listBatches(limit, offset, owner);
    }
    std::vector<JobRecord> batchJobs(const std::string& batchId) { return m_repo.batchJobs(batchId); }  // frame order
    BatchSummary summary(const std::string& batchId) { return m_repo.batchSummary(batchId); }
    // From the jobs, O(frames): for tests.
    BatchSummary recomputedSummary(const std::string& batchId) { return m_repo.recountedBatchSummary(batchId); }
    // Cancels every job of the batch still live; false when there is no such batch.
    bool cancelBatch(const std::string& batchId);
    // Deletes the batch, its jobs, leases and events; returns the deleted job ids.
    std::optional<std::vector<std::string>> removeBatch(const std::string& batchId);

    // The best queued job leased to the worker: highest priority; among equals the
    // group (batch, or a lone job) with the fewest active leases; then the oldest.
    // Nothing for a quarantined worker.
    std::optional<std::pair<LeaseRecord, JobRecord>> leaseNext(const std::string& workerId);
    // Until when (ms) the worker is quarantined; nothing when it may lease.
    std::optional<int64_t> quarantinedUntil(const std::string& workerId) {
        return m_repo.quarantinedUntil(workerId, m_clock.nowMs());
    }
    // Lifts a quarantine and forgets the failures in a row; false: no such worker.
    bool enableWorker(const std::string& workerId) { return m_repo.enableWorker(workerId); }
    std::optional<LeaseRecord> lease(const std::string& id) { return m_repo.lease(id); }
    // Checks a lease without changing it (for uploads); jobId is filled when kOk.
    LeaseStatus check(const std::string& leaseId, std::string* jobId = nullptr);
    LeaseStatus heartbeat(const std::string& leaseId, int passes, std::optional<double> errorEstimate);
    LeaseStatus recordCheckpoint(const std::string& leaseId, int passes);
    LeaseStatus recordPreview(const std::string& leaseId);
    // Appends a `tiles` event (handlers/tiles.cpp stored the tiles) while the lease is live.
    LeaseStatus recordTiles(const std::string& leaseId, const nlohmann::json& event);
    LeaseStatus complete(const std::string& leaseId, int passes, std::optional<double> errorEstimate);
    LeaseStatus fail(const std::string& leaseId, const std::string& message);

    // Worker groups (server/worker_tokens.h). Revoking a group stores its tokens'
    // fingerprints and, in the same transaction, ends every active lease of its workers
    // (lease state revoked) and puts the jobs back in the queue without counting a
    // failure; returns how many were requeued. Calling it again requeues what a lease
    // request racing the revocation took meanwhile.
    int revokeWorkerGroup(const std::string& group, const std::vector<std::string>& fingerprints);
    std::vector<std::string> revokedTokenFingerprints() { return m_repo.revokedTokenFingerprints(); }
    // Whether a worker of the group holds a live lease on a job of the scene now.
    bool groupLeasesScene(const std::string& group, const std::string& sceneId) {
        return m_repo.groupLeasesScene(group, sceneId, m_clock.nowMs());
    }

    // An interactive job's newest camera (handlers/interactive.cpp): its version, or
    // none when the job is finished (or gone).
    std::optional<int> setCamera(const std::string& jobId, const nlohmann::json& camera);

    enum class CancelResult { kCancelled, kNotFound, kAlreadyFinal };
    CancelResult cancel(const std::string& jobId);
    bool remove(const std::string& jobId);  // cancels first when it is still live
    int sweep();                            // expired leases → queued; returns how many

    std::vector<EventRecord> eventsAfter(const std::string& jobId, int64_t afterId, int limit = 500) {
        return m_repo.eventsAfter(jobId, afterId, limit);
    }
    std::map<JobState, int> countByState() { return m_repo.countByState(); }  // every state present
    int activeLeases() { return m_repo.activeLeases(); }
    std::vector<LeaseRecord> activeLeaseList() { return m_repo.activeLeaseList(); }  // lease-age and worker metrics

private:
    void addEvent(const std::string& jobId, api::EventType type, const nlohmann::json& data);
    // Moves the job to state (its batch's sums with it) and appends the state event,
    // and for a frame the batch's frame and progress events; extra joins the state event.
    void setState(const JobRecord& job, JobState state, const nlohmann::json& extra = {});
    LeaseStatus checkLocked(const std::string& leaseId, LeaseRecord* lease);
    void expireLocked(const LeaseRecord& lease);
    void failLocked(const std::string& jobId, const std::string& message);
    void leaseFailedLocked(const std::string& workerId);
    // JobLimitError when adding jobs for owner would pass either limit (0: none).
    void checkLimitsLocked(const std::string& owner, int64_t adding, int maxActiveForOwner, int maxQueued);
    std::string insertJobLocked(const NewJob& job);
    // A "progress" event in the batch's stream: after each frame state change and pass.
    void addBatchProgressLocked(const std::string& batchId);

    Database& m_db;
    const Clock& m_clock;
    Options m_options;
    JobRepository m_repo;
    FairScheduler m_scheduler;
};

}  // namespace pf::server
