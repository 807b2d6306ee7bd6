#include "job_state_machine.h"

#include "api/events.h"
#include "common/log.h"
#include "store/ids.h"

namespace pf::server {
namespace {

// The batch's progress event body (the counts by wire name, as the spec's BatchCounts).
nlohmann::json progressJson(const BatchSummary& b) {
    return {{"state", std::string(api::toString(b.state))}, {"counts", api::jobStateCounts(b.counts)},
            {"passes", b.passesDone},
            {"passesTotal", b.passesTotal}, {"progress", b.progress()}};
}

}  // namespace

JobStateMachine::JobStateMachine(Database& db, const Clock& clock, Options options)
    : m_db(db), m_clock(clock), m_options(options), m_repo(db), m_scheduler(m_repo) {}

void JobStateMachine::addEvent(const std::string& jobId, api::EventType type, const nlohmann::json& data) {
    m_repo.addEvent(jobId, type, data, m_clock.nowMs());
}

void JobStateMachine::setState(const JobRecord& job, JobState state, const nlohmann::json& extra) {
    const int64_t now = m_clock.nowMs();
    m_repo.setJobState(job.id, state, now);
    if (!job.batchId.empty()) {
        // A done frame counts all its passes (one may stop early on its target error).
        const int64_t before = countedPasses(job.state, job.passesDone, job.passesTotal);
        const int64_t after = countedPasses(state, job.passesDone, job.passesTotal);
        m_repo.moveBatchFrame(job.batchId, job.state, state, after - before, now);
    }
    nlohmann::json data = api::StateEvent{state, job.state}.toJson();
    if (extra.is_object()) data.update(extra);
    addEvent(job.id, api::EventType::kState, data);
    if (!job.batchId.empty()) {
        // The batch's own stream: this frame's change, then where the batch stands.
        addEvent(job.batchId, api::EventType::kFrame,
                 api::FrameEvent{job.id, job.frame.value_or(0), state, job.state}.toJson());
        addBatchProgressLocked(job.batchId);
    }
}

void JobStateMachine::addBatchProgressLocked(const std::string& batchId) {
    addEvent(batchId, api::EventType::kProgress, progressJson(m_repo.batchSummary(batchId)));
}

std::pair<JobRecord, bool> JobStateMachine::create(const NewJob& n) {
    Transaction t(m_db);
    if (auto id = m_repo.jobIdByIdempotencyKey(n.idempotencyKey)) {
        t.commit();
        return {*job(*id), false};
    }
    checkLimitsLocked(n.owner, 1, n.maxActiveForOwner, n.maxQueued);
    const std::string id = insertJobLocked(n);
    t.commit();
    return {*job(id), true};
}

void JobStateMachine::checkLimitsLocked(const std::string& owner, int64_t adding, int maxActiveForOwner,
                                        int maxQueued) {
    if (maxQueued > 0 && m_repo.countQueued() + adding > maxQueued) throw JobLimitError(true, maxQueued);
    if (maxActiveForOwner > 0 && m_repo.countLive(owner) + adding > maxActiveForOwner)
        throw JobLimitError(false, maxActiveForOwner);
}

std::string JobStateMachine::insertJobLocked(const NewJob& n) {
    const std::string id = newJobId();
    m_repo.insertJob(id, n, m_clock.nowMs());
    addEvent(id, api::EventType::kState, api::StateEvent{JobState::kQueued, std::nullopt}.toJson());
    return id;
}

std::pair<BatchRecord, bool> JobStateMachine::createBatch(const NewBatch& n) {
    Transaction t(m_db);
    if (auto id = m_repo.batchIdByIdempotencyKey(n.idempotencyKey)) {
        t.commit();
        return {*batch(*id), false};
    }
    checkLimitsLocked(n.owner, int64_t(n.frames.size()), n.maxActiveForOwner, n.maxQueued);
    const std::string id = newBatchId();
    m_repo.insertBatch(id, n, m_clock.nowMs());
    for (size_t i = 0; i < n.frames.size(); ++i) {
        NewJob job;
        job.sceneId = n.sceneId;
        job.name = n.name.empty() ? "frame " + std::to_string(i) : n.name + " frame " + std::to_string(i);
        if (job.name.size() > 200) job.name = "frame " + std::to_string(i);
        job.priority = n.priority;
        job.settings = n.frames[i].first;
        job.passesTotal = n.frames[i].second;
        job.labels = n.labels;
        job.batchId = id;
        job.frame = int(i);
        job.owner = n.owner;
        insertJobLocked(job);
        m_repo.addToBatch(id, JobState::kQueued, 1, 0);
        m_repo.addToBatchPassesTotal(id, job.passesTotal);
    }
    addBatchProgressLocked(id);
    t.commit();
    return {*batch(id), true};
}

bool JobStateMachine::cancelBatch(const std::string& batchId) {
    Transaction t(m_db);
    if (!batch(batchId)) return false;
    const std::vector<JobRecord> live = m_repo.liveBatchJobs(batchId);
    m_repo.setBatchCancelled(batchId, m_clock.nowMs());
    for (const auto& j : live) {
        const std::optional<JobState> next = transition(j.state, JobEvent::kCancel);
        if (!next) continue;  // liveBatchJobs holds live jobs only: never taken
        m_repo.cancelActiveLeases(j.id);
        setState(j, *next);
    }
    t.commit();
    return true;
}

std::optional<std::vector<std::string>> JobStateMachine::removeBatch(const std::string& batchId) {
    Transaction t(m_db);
    if (!batch(batchId)) return std::nullopt;
    std::vector<std::string> ids = m_repo.batchJobIds(batchId);
    m_repo.deleteBatch(batchId);
    t.commit();
    return ids;
}

std::optional<std::pair<LeaseRecord, JobRecord>> JobStateMachine::leaseNext(const std::string& workerId) {
    Transaction t(m_db);
    if (quarantinedUntil(workerId)) return std::nullopt;
    std::optional<JobRecord> next = m_scheduler.next();
    if (!next) return std::nullopt;
    const std::optional<JobState> leased = transition(next->state, JobEvent::kLease);
    if (!leased) throw StoreError("JobStateMachine::leaseNext(): the scheduler chose job " + next->id + ", which is " +
                                  std::string(api::toString(next->state)));
    const int64_t now = m_clock.nowMs();
    const LeaseRecord lease{newLeaseId(),     next->id, workerId, LeaseState::kActive, next->checkpointPasses,
                            now,              now + m_options.leaseMs};
    m_repo.insertLease(lease);
    m_repo.setJobWorker(next->id, workerId);
    setState(*next, *leased, {{"worker", workerId}, {"lease", lease.id}, {"resumeFromPass", lease.startPass}});
    t.commit();
    log::info("jobs", "leased",
              {{"job", lease.jobId}, {"lease", lease.id}, {"worker", workerId}, {"startPass", lease.startPass}});
    return std::make_pair(lease, *job(next->id));
}

void JobStateMachine::leaseFailedLocked(const std::string& workerId) {
    // At the limit (and on every failure after it until a success) the worker sits out a
    // cool-down: a broken GPU or driver must not drain the queue into failed jobs.
    m_repo.recordWorkerFailure(workerId, m_options.workerFailureLimit, m_clock.nowMs() + m_options.quarantineMs);
}

LeaseStatus JobStateMachine::checkLocked(const std::string& leaseId, LeaseRecord* out) {
    std::optional<LeaseRecord> l = lease(leaseId);
    if (!l || !job(l->jobId)) return LeaseStatus::kUnknown;
    *out = *l;
    const LeaseVerdict verdict = judgeLease(l->state, l->expiresMs, m_clock.nowMs());
    if (verdict.expireNow) expireLocked(*l);
    return verdict.status;
}

LeaseStatus JobStateMachine::check(const std::string& leaseId, std::string* jobId) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    t.commit();
    if (status == LeaseStatus::kOk && jobId) *jobId = l.jobId;
    return status;
}

void JobStateMachine::expireLocked(const LeaseRecord& lease) {
    m_repo.setLeaseState(lease.id, LeaseState::kExpired);
    leaseFailedLocked(lease.workerId);
    log::warn("jobs", "lease expired", {{"job", lease.jobId}, {"lease", lease.id}, {"worker", lease.workerId}});
    std::optional<JobRecord> j = job(lease.jobId);
    if (j && transition(j->state, JobEvent::kLeaseLost, j->failures + 1, m_options.retryLimit))
        failLocked(j->id, "lease " + lease.id + " expired");
}

void JobStateMachine::failLocked(const std::string& jobId, const std::string& message) {
    const JobRecord j = *job(jobId);
    const int failures = j.failures + 1;
    const std::optional<JobState> next = transition(j.state, JobEvent::kLeaseLost, failures, m_options.retryLimit);
    if (!next) throw StoreError("JobStateMachine::failLocked(): job " + jobId + " is " +
                                std::string(api::toString(j.state)) + ", no lease to lose");
    m_repo.recordFailure(jobId, failures, message);
    setState(j, *next, {{"reason", message}, {"failures", failures}});
}

LeaseStatus JobStateMachine::heartbeat(const std::string& leaseId, int passes, std::optional<double> errorEstimate) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    if (status != LeaseStatus::kOk) {
        t.commit();
        return status;
    }
    const int64_t now = m_clock.nowMs();
    const JobRecord j = *job(l.jobId);
    m_repo.setLeaseExpiry(leaseId, now + m_options.leaseMs);
    m_repo.recordWorkerSeen(l.workerId, now);
    m_repo.recordProgress(l.jobId, passes, errorEstimate, now);
    if (!j.batchId.empty()) m_repo.addToBatch(j.batchId, j.state, 0, int64_t(passes) - j.passesDone);
    if (auto next = transition(j.state, JobEvent::kFirstHeartbeat))
        setState(j, *next, {{"worker", l.workerId}});
    else if (!j.batchId.empty())
        addBatchProgressLocked(j.batchId);
    nlohmann::json progress = {{"passes", passes}, {"passesTotal", j.passesTotal}, {"lease", leaseId},
                               {"startPass", l.startPass}};
    progress["errorEstimate"] = errorEstimate ? nlohmann::json(*errorEstimate) : nlohmann::json();
    addEvent(l.jobId, api::EventType::kProgress, progress);
    t.commit();
    return LeaseStatus::kOk;
}

LeaseStatus JobStateMachine::recordCheckpoint(const std::string& leaseId, int passes) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    if (status == LeaseStatus::kOk) m_repo.recordCheckpoint(l.jobId, passes);
    t.commit();
    return status;
}

LeaseStatus JobStateMachine::recordPreview(const std::string& leaseId) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    if (status == LeaseStatus::kOk) {
        m_repo.markPreview(l.jobId);
        const JobRecord j = *job(l.jobId);
        // The whole frame is one tile for now: the worker uploads a full preview.
        addEvent(l.jobId, api::EventType::kTile,
                 {{"x", 0},
                  {"y", 0},
                  {"width", j.settings.value("width", 0)},
                  {"height", j.settings.value("height", 0)},
                  {"passes", j.passesDone},
                  {"url", "/api/v1/jobs/" + l.jobId + "/preview.png"}});
    }
    t.commit();
    return status;
}

LeaseStatus JobStateMachine::recordTiles(const std::string& leaseId, const nlohmann::json& event) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    if (status == LeaseStatus::kOk) addEvent(l.jobId, api::EventType::kTiles, event);
    t.commit();
    return status;
}

LeaseStatus JobStateMachine::complete(const std::string& leaseId, int passes, std::optional<double> errorEstimate) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    if (status != LeaseStatus::kOk) {
        t.commit();
        return status;
    }
    const JobRecord before = *job(l.jobId);
    const std::optional<JobState> done = transition(before.state, JobEvent::kComplete);
    if (!done) throw StoreError("JobStateMachine::complete(): job " + before.id + " is " +
                                std::string(api::toString(before.state)) + " under an active lease");
    m_repo.setLeaseState(leaseId, LeaseState::kDone);
    m_repo.recordWorkerSuccess(l.workerId);
    m_repo.recordResult(l.jobId, passes, errorEstimate);
    if (!before.batchId.empty())
        m_repo.addToBatch(before.batchId, before.state, 0, int64_t(passes) - before.passesDone);
    setState(*job(l.jobId), *done, {{"passes", passes}});
    t.commit();
    log::info("jobs", "done", {{"job", l.jobId}, {"lease", leaseId}, {"worker", l.workerId}, {"passes", passes}});
    return LeaseStatus::kOk;
}

LeaseStatus JobStateMachine::fail(const std::string& leaseId, const std::string& message) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    if (status != LeaseStatus::kOk) {
        t.commit();
        return status;
    }
    m_repo.setLeaseState(leaseId, LeaseState::kFailed);
    leaseFailedLocked(l.workerId);
    failLocked(l.jobId, message);
    t.commit();
    log::warn("jobs", "the worker reported a failure: " + message,
              {{"job", l.jobId}, {"lease", leaseId}, {"worker", l.workerId}});
    return LeaseStatus::kOk;
}

int JobStateMachine::revokeWorkerGroup(const std::string& group, const std::vector<std::string>& fingerprints) {
    Transaction t(m_db);
    const int64_t now = m_clock.nowMs();
    for (const auto& f : fingerprints) m_repo.addTokenRevocation(f, group, now);
    const std::vector<LeaseRecord> leases = m_repo.activeGroupLeases(group);
    for (const auto& l : leases) {
        m_repo.setLeaseState(l.id, LeaseState::kRevoked);
        const std::optional<JobRecord> j = job(l.jobId);
        const std::optional<JobState> next = j ? transition(j->state, JobEvent::kWorkerRevoked) : std::nullopt;
        if (!next) continue;  // an active lease's job is leased or running: never taken
        m_repo.setJobWorker(j->id, "");
        setState(*j, *next, {{"reason", "the worker's token was revoked"}, {"lease", l.id}, {"worker", l.workerId}});
    }
    t.commit();
    for (const auto& l : leases)
        log::warn("jobs", "requeued: the worker's token was revoked",
                  {{"job", l.jobId}, {"lease", l.id}, {"worker", l.workerId}, {"group", group}});
    return int(leases.size());
}

std::optional<int> JobStateMachine::setCamera(const std::string& jobId, const nlohmann::json& camera) {
    Transaction t(m_db);
    std::optional<JobRecord> j = job(jobId);
    if (!j || j->terminal()) return std::nullopt;
    const int version = m_repo.setCamera(jobId, camera, m_clock.nowMs());
    t.commit();
    return version;
}

JobStateMachine::CancelResult JobStateMachine::cancel(const std::string& jobId) {
    Transaction t(m_db);
    std::optional<JobRecord> j = job(jobId);
    if (!j) return CancelResult::kNotFound;
    const std::optional<JobState> next = transition(j->state, JobEvent::kCancel);
    if (!next) return CancelResult::kAlreadyFinal;
    m_repo.cancelActiveLeases(jobId);
    setState(*j, *next);
    t.commit();
    return CancelResult::kCancelled;
}

bool JobStateMachine::remove(const std::string& jobId) {
    Transaction t(m_db);
    std::optional<JobRecord> j = job(jobId);
    if (!j) return false;
    if (!j->batchId.empty()) {
        m_repo.addToBatch(j->batchId, j->state, -1, -countedPasses(j->state, j->passesDone, j->passesTotal));
        m_repo.addToBatchPassesTotal(j->batchId, -int64_t(j->passesTotal));
    }
    m_repo.deleteJob(jobId);
    t.commit();
    return true;
}

int JobStateMachine::sweep() {
    Transaction t(m_db);
    const std::vector<LeaseRecord> expired = m_repo.expiredLeases(m_clock.nowMs());
    for (const auto& l : expired) expireLocked(l);
    t.commit();
    return int(expired.size());
}

}  // namespace pf::server
