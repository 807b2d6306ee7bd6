#include "job_state_machine.h"

#include <algorithm>

#include "api/events.h"
#include "common/log.h"
#include "store/ids.h"

namespace pf::server {
namespace {

// A batch's state from its jobs' counts by state name (transitions.h decides).
std::string batchState(const std::map<std::string, int>& counts, int total) {
    std::map<JobState, int> byState;
    for (const auto& [name, n] : counts)
        if (auto s = api::parseJobState(name)) byState[*s] += n;
    return std::string(api::toString(server::batchState(byState, total)));
}

JobState stateOf(const std::string& name) { return api::parseJobState(name).value_or(JobState::kFailed); }

bool isFinishedName(const std::string& name) {
    auto s = api::parseJobState(name);
    return s && api::isFinished(*s);
}

SqlValue optionalReal(std::optional<double> v) { return v ? SqlValue(*v) : SqlValue(nullptr); }

}  // namespace

const std::vector<std::string>& JobStateMachine::states() { return stateNames(); }

JobStateMachine::JobStateMachine(Database& db, const Clock& clock, Options options)
    : m_db(db), m_clock(clock), m_options(options), m_repo(db), m_scheduler(db, m_repo) {}

void JobStateMachine::addEvent(const std::string& jobId, api::EventType type, const nlohmann::json& data) {
    m_db.execute("INSERT INTO events(job_id, type, data, created_ms) VALUES (?, ?, ?, ?)",
                 {jobId, std::string(api::toString(type)), data.dump(), m_clock.nowMs()});
}

void JobStateMachine::setState(const JobRecord& job, const std::string& state, const nlohmann::json& extra) {
    const int64_t now = m_clock.nowMs();
    const bool final = isFinishedName(state);
    m_db.execute("UPDATE jobs SET state = ?, updated_ms = ?, finished_ms = CASE WHEN ? THEN ? ELSE finished_ms END, "
                 "started_ms = CASE WHEN ? = 'running' AND started_ms IS NULL THEN ? ELSE started_ms END WHERE id = ?",
                 {state, now, int64_t(final), now, state, now, job.id});
    if (!job.batchId.empty()) {
        // A done frame counts all its passes (one may stop early on its target error).
        const int64_t before = countedPasses(job.jobState(), job.passesDone, job.passesTotal);
        const int64_t after = countedPasses(stateOf(state), job.passesDone, job.passesTotal);
        addToBatchLocked(job.batchId, job.state, -1, 0);
        addToBatchLocked(job.batchId, state, 1, after - before);
        m_db.execute("UPDATE batches SET started_ms = CASE WHEN ? = 'running' THEN COALESCE(started_ms, ?) ELSE started_ms END, "
                     "finished_ms = CASE WHEN ? THEN MAX(COALESCE(finished_ms, 0), ?) ELSE finished_ms END WHERE id = ?",
                     {state, now, int64_t(final), now, job.batchId});
    }
    nlohmann::json data = api::StateEvent{stateOf(state), job.jobState()}.toJson();
    if (extra.is_object()) data.update(extra);
    addEvent(job.id, api::EventType::kState, data);
    if (!job.batchId.empty()) {
        // The batch's own stream: this frame's change, then where the batch stands.
        addEvent(job.batchId, api::EventType::kFrame,
                 api::FrameEvent{job.id, job.frame.value_or(0), stateOf(state), job.jobState()}.toJson());
        addBatchProgressLocked(job.batchId);
    }
}

void JobStateMachine::addBatchProgressLocked(const std::string& batchId) {
    const BatchSummary b = summaryLocked(batchId);
    addEvent(batchId, api::EventType::kProgress,
             {{"state", b.state}, {"counts", b.counts}, {"passes", b.passesDone}, {"passesTotal", b.passesTotal},
              {"progress", b.progress()}});
}


std::pair<JobRecord, bool> JobStateMachine::create(const NewJob& n) {
    Transaction t(m_db);
    if (auto id = m_repo.idByIdempotencyKey("jobs", n.idempotencyKey)) {
        t.commit();
        return {*job(*id), false};
    }
    checkLimitsLocked(n.owner, 1, n.maxActiveForOwner, n.maxQueued);
    const std::string id = insertJobLocked(n);
    t.commit();
    return {*job(id), true};
}

void JobStateMachine::checkLimitsLocked(const std::string& owner, int64_t adding, int maxActiveForOwner, int maxQueued) {
    auto count = [this](const char* sql, const std::string& owner) {
        Statement s = m_db.prepare(sql);
        if (!owner.empty()) s.bind(1, owner);
        s.step();
        return s.integer(0);
    };
    if (maxQueued > 0 && count("SELECT COUNT(*) FROM jobs WHERE state = 'queued'", "") + adding > maxQueued)
        throw JobLimitError(true, maxQueued);
    if (maxActiveForOwner > 0 &&
        count("SELECT COUNT(*) FROM jobs WHERE owner = ? AND state IN ('queued', 'leased', 'running')", owner) + adding >
            maxActiveForOwner)
        throw JobLimitError(false, maxActiveForOwner);
}

std::string JobStateMachine::insertJobLocked(const NewJob& n) {
    const std::string id = newJobId();
    const int64_t now = m_clock.nowMs();
    m_db.execute("INSERT INTO jobs(id, seq, scene_id, name, priority, settings, state, passes_total, "
                 "idempotency_key, created_ms, updated_ms, batch_id, frame, labels, owner) "
                 "VALUES (?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM jobs), ?, ?, ?, ?, 'queued', ?, ?, ?, ?, ?, ?, ?, ?)",
                 {id, n.sceneId, n.name, int64_t(n.priority), n.settings.dump(), int64_t(n.passesTotal),
                  n.idempotencyKey.empty() ? SqlValue(nullptr) : SqlValue(n.idempotencyKey), now, now,
                  n.batchId.empty() ? SqlValue(nullptr) : SqlValue(n.batchId),
                  n.frame ? SqlValue(int64_t(*n.frame)) : SqlValue(nullptr), n.labels.dump(), n.owner});
    addEvent(id, api::EventType::kState, api::StateEvent{JobState::kQueued, std::nullopt}.toJson());
    return id;
}

std::pair<BatchRecord, bool> JobStateMachine::createBatch(const NewBatch& n) {
    Transaction t(m_db);
    if (auto id = m_repo.idByIdempotencyKey("batches", n.idempotencyKey)) {
        t.commit();
        return {*batch(*id), false};
    }
    checkLimitsLocked(n.owner, int64_t(n.frames.size()), n.maxActiveForOwner, n.maxQueued);
    const std::string id = newBatchId();
    const int64_t now = m_clock.nowMs();
    m_db.execute("INSERT INTO batches(id, seq, scene_id, name, priority, labels, settings, frames, idempotency_key, "
                 "created_ms, owner) VALUES (?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM batches), ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                 {id, n.sceneId, n.name, int64_t(n.priority), n.labels.dump(), n.settings.dump(),
                  int64_t(n.frames.size()), n.idempotencyKey.empty() ? SqlValue(nullptr) : SqlValue(n.idempotencyKey),
                  now, n.owner});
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
        addToBatchLocked(id, "queued", 1, 0);
        m_db.execute("UPDATE batches SET passes_total = passes_total + ? WHERE id = ?", {int64_t(job.passesTotal), id});
    }
    const BatchSummary b = summaryLocked(id);
    addEvent(id, api::EventType::kProgress, {{"state", b.state}, {"counts", b.counts}, {"passes", 0}, {"passesTotal", b.passesTotal},
                              {"progress", 0.0}});
    t.commit();
    return {*batch(id), true};
}




BatchSummary JobStateMachine::summary(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    return summaryLocked(batchId);
}

void JobStateMachine::addToBatchLocked(const std::string& batchId, const std::string& state, int count, int64_t passes) {
    const auto& known = states();
    if (std::find(known.begin(), known.end(), state) == known.end()) throw StoreError("addToBatchLocked(): state " + state);
    // The column name comes from the fixed list of states, never from a request.
    m_db.execute("UPDATE batches SET n_" + state + " = n_" + state + " + ?, passes_done = passes_done + ? WHERE id = ?",
                 {int64_t(count), passes, batchId});
}

BatchSummary JobStateMachine::summaryLocked(const std::string& batchId) {
    BatchSummary b;
    Statement s = m_db.prepare("SELECT n_queued, n_leased, n_running, n_done, n_failed, n_cancelled, passes_done, "
                               "passes_total, started_ms, finished_ms FROM batches WHERE id = ?");
    s.bind(1, batchId);
    int total = 0;
    if (s.step()) {
        for (size_t i = 0; i < states().size(); ++i) {
            b.counts[states()[i]] = int(s.integer(int(i)));
            total += int(s.integer(int(i)));
        }
        b.passesDone = s.integer(6);
        b.passesTotal = s.integer(7);
        if (!s.isNull(8)) b.startedMs = s.integer(8);
        if (!s.isNull(9)) b.finishedMs = s.integer(9);
    } else {
        for (const auto& state : states()) b.counts[state] = 0;
    }
    b.state = batchState(b.counts, total);
    if (b.state == "queued" || b.state == "running") b.finishedMs.reset();
    return b;
}

BatchSummary JobStateMachine::recomputedSummary(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    BatchSummary b;
    for (const auto& state : states()) b.counts[state] = 0;
    Statement s = m_db.prepare("SELECT state, COUNT(*), SUM(passes_done), SUM(passes_total), MIN(started_ms), "
                               "MAX(finished_ms) FROM jobs WHERE batch_id = ? GROUP BY state");
    s.bind(1, batchId);
    int total = 0;
    std::optional<int64_t> finished;
    while (s.step()) {
        const std::string state = s.text(0);
        b.counts[state] = int(s.integer(1));
        total += int(s.integer(1));
        b.passesDone += state == "done" ? s.integer(3) : s.integer(2);
        b.passesTotal += s.integer(3);
        if (!s.isNull(4) && (!b.startedMs || s.integer(4) < *b.startedMs)) b.startedMs = s.integer(4);
        if (!s.isNull(5) && (!finished || s.integer(5) > *finished)) finished = s.integer(5);
    }
    b.state = batchState(b.counts, total);
    if (b.state != "queued" && b.state != "running") b.finishedMs = finished;
    return b;
}

bool JobStateMachine::cancelBatch(const std::string& batchId) {
    Transaction t(m_db);
    if (!batch(batchId)) return false;
    const std::vector<JobRecord> live = m_repo.liveBatchJobs(batchId);
    m_db.execute("UPDATE batches SET cancelled_ms = ? WHERE id = ?", {m_clock.nowMs(), batchId});
    for (const auto& j : live) {
        m_db.execute("UPDATE leases SET state = 'cancelled' WHERE job_id = ? AND state = 'active'", {j.id});
        setState(j, "cancelled");
    }
    t.commit();
    return true;
}

std::optional<std::vector<std::string>> JobStateMachine::removeBatch(const std::string& batchId) {
    Transaction t(m_db);
    if (!batch(batchId)) return std::nullopt;
    std::vector<std::string> ids;
    {
        Statement s = m_db.prepare("SELECT id FROM jobs WHERE batch_id = ?");
        s.bind(1, batchId);
        while (s.step()) ids.push_back(s.text(0));
    }
    m_db.execute("DELETE FROM leases WHERE job_id IN (SELECT id FROM jobs WHERE batch_id = ?)", {batchId});
    m_db.execute("DELETE FROM events WHERE job_id IN (SELECT id FROM jobs WHERE batch_id = ?) OR job_id = ?",
                 {batchId, batchId});
    m_db.execute("DELETE FROM jobs WHERE batch_id = ?", {batchId});
    m_db.execute("DELETE FROM batches WHERE id = ?", {batchId});
    t.commit();
    return ids;
}




std::optional<std::pair<LeaseRecord, JobRecord>> JobStateMachine::leaseNext(const std::string& workerId) {
    Transaction t(m_db);
    if (quarantinedUntil(workerId)) return std::nullopt;
    std::optional<JobRecord> next = m_scheduler.next();
    if (!next) return std::nullopt;
    const int64_t now = m_clock.nowMs();
    LeaseRecord lease{newLeaseId(), next->id, workerId, "active", next->checkpointPasses, now, now + m_options.leaseMs};
    m_db.execute("INSERT INTO leases(id, job_id, worker_id, state, start_pass, created_ms, expires_ms) "
                 "VALUES (?, ?, ?, 'active', ?, ?, ?)",
                 {lease.id, lease.jobId, workerId, int64_t(lease.startPass), now, lease.expiresMs});
    m_db.execute("UPDATE jobs SET worker_id = ? WHERE id = ?", {workerId, next->id});
    const JobState leased = transition(next->jobState(), JobEvent::kLease).value_or(JobState::kLeased);
    setState(*next, std::string(api::toString(leased)), {{"worker", workerId}, {"lease", lease.id}, {"resumeFromPass", lease.startPass}});
    t.commit();
    log::info("jobs", "leased",
              {{"job", lease.jobId}, {"lease", lease.id}, {"worker", workerId}, {"startPass", lease.startPass}});
    return std::make_pair(lease, *job(next->id));
}


std::optional<int64_t> JobStateMachine::quarantinedUntil(const std::string& workerId) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT quarantined_until_ms FROM workers WHERE id = ?");
    s.bind(1, workerId);
    if (!s.step() || s.isNull(0) || s.integer(0) <= m_clock.nowMs()) return std::nullopt;
    return s.integer(0);
}

bool JobStateMachine::enableWorker(const std::string& workerId) {
    return m_db.execute("UPDATE workers SET quarantined_until_ms = NULL, consecutive_failures = 0 WHERE id = ?",
                        {workerId}) > 0;
}

void JobStateMachine::leaseFailedLocked(const std::string& workerId) {
    m_db.execute("UPDATE workers SET failures = failures + 1, consecutive_failures = consecutive_failures + 1 "
                 "WHERE id = ?",
                 {workerId});
    // At the limit (and on every failure after it until a success) the worker sits out a
    // cool-down: a broken GPU or driver must not drain the queue into failed jobs.
    m_db.execute("UPDATE workers SET quarantined_until_ms = ? WHERE id = ? AND consecutive_failures >= ?",
                 {m_clock.nowMs() + m_options.quarantineMs, workerId, int64_t(m_options.workerFailureLimit)});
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
    m_db.execute("UPDATE leases SET state = 'expired' WHERE id = ?", {lease.id});
    leaseFailedLocked(lease.workerId);
    log::warn("jobs", "lease expired", {{"job", lease.jobId}, {"lease", lease.id}, {"worker", lease.workerId}});
    std::optional<JobRecord> j = job(lease.jobId);
    if (j && transition(j->jobState(), JobEvent::kLeaseLost, j->failures + 1, m_options.retryLimit))
        failLocked(j->id, "lease " + lease.id + " expired");
}

void JobStateMachine::failLocked(const std::string& jobId, const std::string& message) {
    std::optional<JobRecord> j = job(jobId);
    const int failures = j->failures + 1;
    m_db.execute("UPDATE jobs SET failures = ?, error_message = ?, worker_id = NULL WHERE id = ?",
                 {int64_t(failures), message, jobId});
    const bool retry = failures < m_options.retryLimit;
    const JobState next = transition(j->jobState(), JobEvent::kLeaseLost, failures, m_options.retryLimit)
                              .value_or(retry ? JobState::kQueued : JobState::kFailed);
    setState(*j, std::string(api::toString(next)), {{"reason", message}, {"failures", failures}});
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
    std::optional<JobRecord> j = job(l.jobId);
    m_db.execute("UPDATE leases SET expires_ms = ? WHERE id = ?", {now + m_options.leaseMs, leaseId});
    m_db.execute("UPDATE workers SET last_seen_ms = ? WHERE id = ?", {now, l.workerId});
    m_db.execute("UPDATE jobs SET passes_done = ?, error_estimate = ?, updated_ms = ? WHERE id = ?",
                 {int64_t(passes), optionalReal(errorEstimate), now, l.jobId});
    if (!j->batchId.empty()) addToBatchLocked(j->batchId, j->state, 0, int64_t(passes) - j->passesDone);
    if (auto next = transition(j->jobState(), JobEvent::kFirstHeartbeat))
        setState(*j, std::string(api::toString(*next)), {{"worker", l.workerId}});
    else if (!j->batchId.empty()) addBatchProgressLocked(j->batchId);
    nlohmann::json progress = {{"passes", passes}, {"passesTotal", j->passesTotal}, {"lease", leaseId},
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
    if (status == LeaseStatus::kOk)
        m_db.execute("UPDATE jobs SET checkpoint_passes = ? WHERE id = ?", {int64_t(passes), l.jobId});
    t.commit();
    return status;
}

LeaseStatus JobStateMachine::recordPreview(const std::string& leaseId) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    if (status == LeaseStatus::kOk) {
        m_db.execute("UPDATE jobs SET has_preview = 1 WHERE id = ?", {l.jobId});
        std::optional<JobRecord> j = job(l.jobId);
        nlohmann::json settings = j->settings;
        // The whole frame is one tile for now: the worker uploads a full preview.
        addEvent(l.jobId, api::EventType::kTile,
                 {{"x", 0}, {"y", 0}, {"width", settings.value("width", 0)}, {"height", settings.value("height", 0)},
                  {"passes", j->passesDone}, {"url", "/api/v1/jobs/" + l.jobId + "/preview.png"}});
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
    m_db.execute("UPDATE leases SET state = 'done' WHERE id = ?", {leaseId});
    m_db.execute("UPDATE workers SET consecutive_failures = 0 WHERE id = ?", {l.workerId});
    const JobRecord before = *job(l.jobId);
    m_db.execute("UPDATE jobs SET has_result = 1, passes_done = ?, error_estimate = ? WHERE id = ?",
                 {int64_t(passes), optionalReal(errorEstimate), l.jobId});
    if (!before.batchId.empty()) addToBatchLocked(before.batchId, before.state, 0, int64_t(passes) - before.passesDone);
    const JobRecord after = *job(l.jobId);
    const JobState done = transition(after.jobState(), JobEvent::kComplete).value_or(JobState::kDone);
    setState(after, std::string(api::toString(done)), {{"passes", passes}});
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
    m_db.execute("UPDATE leases SET state = 'failed' WHERE id = ?", {leaseId});
    leaseFailedLocked(l.workerId);
    failLocked(l.jobId, message);
    t.commit();
    log::warn("jobs", "the worker reported a failure: " + message,
              {{"job", l.jobId}, {"lease", leaseId}, {"worker", l.workerId}});
    return LeaseStatus::kOk;
}

JobStateMachine::CancelResult JobStateMachine::cancel(const std::string& jobId) {
    Transaction t(m_db);
    std::optional<JobRecord> j = job(jobId);
    if (!j) return CancelResult::kNotFound;
    const std::optional<JobState> next = transition(j->jobState(), JobEvent::kCancel);
    if (!next) return CancelResult::kAlreadyFinal;
    m_db.execute("UPDATE leases SET state = 'cancelled' WHERE job_id = ? AND state = 'active'", {jobId});
    setState(*j, std::string(api::toString(*next)));
    t.commit();
    return CancelResult::kCancelled;
}

bool JobStateMachine::remove(const std::string& jobId) {
    Transaction t(m_db);
    std::optional<JobRecord> j = job(jobId);
    if (!j) return false;
    if (!j->batchId.empty()) {
        addToBatchLocked(j->batchId, j->state, -1, -countedPasses(j->jobState(), j->passesDone, j->passesTotal));
        m_db.execute("UPDATE batches SET passes_total = passes_total - ? WHERE id = ?",
                     {int64_t(j->passesTotal), j->batchId});
    }
    m_db.execute("DELETE FROM leases WHERE job_id = ?", {jobId});
    m_db.execute("DELETE FROM events WHERE job_id = ?", {jobId});
    m_db.execute("DELETE FROM jobs WHERE id = ?", {jobId});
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
