#include "job_state_machine.h"

#include <algorithm>

#include "common/log.h"
#include "store/ids.h"

namespace pf::server {
namespace {

const char* kJobColumns =
    "id, scene_id, name, state, priority, settings, passes_done, passes_total, checkpoint_passes, "
    "failures, error_estimate, error_message, worker_id, has_preview, has_result, created_ms, "
    "updated_ms, started_ms, finished_ms, batch_id, frame, labels, owner";

const char* kBatchColumns = "id, scene_id, name, priority, labels, settings, frames, cancelled_ms, created_ms, owner";

JobRecord readJob(const Statement& s) {
    JobRecord j;
    j.id = s.text(0);
    j.sceneId = s.text(1);
    j.name = s.text(2);
    j.state = s.text(3);
    j.priority = int(s.integer(4));
    j.settings = nlohmann::json::parse(s.text(5));
    j.passesDone = int(s.integer(6));
    j.passesTotal = int(s.integer(7));
    j.checkpointPasses = int(s.integer(8));
    j.failures = int(s.integer(9));
    if (!s.isNull(10)) j.errorEstimate = s.real(10);
    j.errorMessage = s.text(11);
    j.workerId = s.text(12);
    j.hasPreview = s.integer(13) != 0;
    j.hasResult = s.integer(14) != 0;
    j.createdMs = s.integer(15);
    j.updatedMs = s.integer(16);
    if (!s.isNull(17)) j.startedMs = s.integer(17);
    if (!s.isNull(18)) j.finishedMs = s.integer(18);
    j.batchId = s.text(19);
    if (!s.isNull(20)) j.frame = int(s.integer(20));
    j.labels = nlohmann::json::parse(s.text(21));
    j.owner = s.text(22);
    return j;
}

BatchRecord readBatch(const Statement& s) {
    BatchRecord b;
    b.id = s.text(0);
    b.sceneId = s.text(1);
    b.name = s.text(2);
    b.priority = int(s.integer(3));
    b.labels = nlohmann::json::parse(s.text(4));
    b.settings = nlohmann::json::parse(s.text(5));
    b.frames = int(s.integer(6));
    if (!s.isNull(7)) b.cancelledMs = s.integer(7);
    b.createdMs = s.integer(8);
    b.owner = s.text(9);
    return b;
}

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

LeaseRecord readLease(const Statement& s) {
    return {s.text(0), s.text(1), s.text(2), s.text(3), int(s.integer(4)), s.integer(5), s.integer(6)};
}

SqlValue optionalReal(std::optional<double> v) { return v ? SqlValue(*v) : SqlValue(nullptr); }

}  // namespace

const std::vector<std::string>& JobStateMachine::states() {
    static const std::vector<std::string> k = [] {
        std::vector<std::string> out;
        for (JobState s : api::kAllJobStates) out.emplace_back(api::toString(s));
        return out;
    }();
    return k;
}

JobStateMachine::JobStateMachine(Database& db, const Clock& clock, Options options)
    : m_db(db), m_clock(clock), m_options(options) {}

void JobStateMachine::addEvent(const std::string& jobId, const std::string& type, const nlohmann::json& data) {
    m_db.execute("INSERT INTO events(job_id, type, data, created_ms) VALUES (?, ?, ?, ?)",
                 {jobId, type, data.dump(), m_clock.nowMs()});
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
    nlohmann::json data = {{"state", state}, {"previous", job.state}};
    if (extra.is_object()) data.update(extra);
    addEvent(job.id, "state", data);
    if (!job.batchId.empty()) {
        // The batch's own stream: this frame's change, then where the batch stands.
        addEvent(job.batchId, "frame",
                 {{"job", job.id}, {"frame", job.frame.value_or(0)}, {"state", state}, {"previous", job.state}});
        addBatchProgressLocked(job.batchId);
    }
}

void JobStateMachine::addBatchProgressLocked(const std::string& batchId) {
    const BatchSummary b = summaryLocked(batchId);
    addEvent(batchId, "progress",
             {{"state", b.state}, {"counts", b.counts}, {"passes", b.passesDone}, {"passesTotal", b.passesTotal},
              {"progress", b.progress()}});
}

std::optional<std::string> JobStateMachine::idByIdempotencyKeyLocked(const char* table, const std::string& key) {
    if (key.empty()) return std::nullopt;
    // table is "jobs" or "batches", from this file, never from a request.
    Statement s = m_db.prepare(std::string("SELECT id FROM ") + table + " WHERE idempotency_key = ?");
    s.bind(1, key);
    if (!s.step()) return std::nullopt;
    return s.text(0);
}

std::pair<JobRecord, bool> JobStateMachine::create(const NewJob& n) {
    Transaction t(m_db);
    if (auto id = idByIdempotencyKeyLocked("jobs", n.idempotencyKey)) {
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
    addEvent(id, "state", {{"state", "queued"}});
    return id;
}

std::pair<BatchRecord, bool> JobStateMachine::createBatch(const NewBatch& n) {
    Transaction t(m_db);
    if (auto id = idByIdempotencyKeyLocked("batches", n.idempotencyKey)) {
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
    addEvent(id, "progress", {{"state", b.state}, {"counts", b.counts}, {"passes", 0}, {"passesTotal", b.passesTotal},
                              {"progress", 0.0}});
    t.commit();
    return {*batch(id), true};
}

std::optional<BatchRecord> JobStateMachine::batch(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kBatchColumns + " FROM batches WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readBatch(s);
}

std::vector<BatchRecord> JobStateMachine::listBatches(int limit, int offset, const std::string& owner) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kBatchColumns +
                               " FROM batches WHERE (? = '' OR owner = ?) ORDER BY seq DESC LIMIT ? OFFSET ?");
    s.bind(1, owner).bind(2, owner).bind(3, int64_t(limit)).bind(4, int64_t(offset));
    std::vector<BatchRecord> out;
    while (s.step()) out.push_back(readBatch(s));
    return out;
}

std::vector<JobRecord> JobStateMachine::batchJobs(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE batch_id = ? ORDER BY frame");
    s.bind(1, batchId);
    std::vector<JobRecord> out;
    while (s.step()) out.push_back(readJob(s));
    return out;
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
    std::vector<JobRecord> live;
    {
        Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns +
                                   " FROM jobs WHERE batch_id = ? AND state IN ('queued', 'leased', 'running') "
                                   "ORDER BY frame");
        s.bind(1, batchId);
        while (s.step()) live.push_back(readJob(s));
    }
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

std::optional<JobRecord> JobStateMachine::job(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readJob(s);
}

std::vector<JobRecord> JobStateMachine::list(const std::string& state, int limit, int offset, const std::string& owner) {
    JobFilter filter;
    filter.state = state;
    filter.owner = owner;
    return list(filter, limit, offset);
}

std::vector<JobRecord> JobStateMachine::list(const JobFilter& filter, int limit, int offset) {
    std::lock_guard lock(m_db.mutex());
    // Label keys are checked (labels.h) to be plain, so the quoted JSON path is safe;
    // it is bound as a parameter all the same.
    std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE (? = '' OR state = ?) AND (? = '' OR batch_id = ?) AND (? = '' OR owner = ?)";
    for (size_t i = 0; i < filter.labels.size(); ++i) sql += " AND json_extract(labels, ?) = ?";
    sql += " ORDER BY seq DESC LIMIT ? OFFSET ?";
    Statement s = m_db.prepare(sql);
    int n = 0;
    auto next = [&n] { return ++n; };  // one bind a statement: the placeholders in order
    for (const std::string* v : {&filter.state, &filter.state, &filter.batchId, &filter.batchId, &filter.owner, &filter.owner})
        s.bind(next(), *v);
    for (const auto& [key, value] : filter.labels) {
        s.bind(next(), "$.\"" + key + "\"");
        s.bind(next(), value);
    }
    s.bind(next(), int64_t(limit));
    s.bind(next(), int64_t(offset));
    std::vector<JobRecord> out;
    while (s.step()) out.push_back(readJob(s));
    return out;
}

std::optional<std::pair<LeaseRecord, JobRecord>> JobStateMachine::leaseNext(const std::string& workerId) {
    Transaction t(m_db);
    if (quarantinedUntil(workerId)) return std::nullopt;
    std::optional<JobRecord> next = nextQueuedLocked();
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

std::optional<JobRecord> JobStateMachine::nextQueuedLocked() {
    int64_t priority = 0;
    {
        Statement s = m_db.prepare("SELECT priority FROM jobs WHERE state = 'queued' ORDER BY priority DESC LIMIT 1");
        if (!s.step()) return std::nullopt;
        priority = s.integer(0);
    }
    // Candidates: the oldest lone job (its group has no active lease: it is queued) and
    // the oldest queued job of each batch at this priority, found by skipping from one
    // batch id to the next through jobs_queue_batch.
    struct Candidate {
        std::string jobId;
        int64_t active = 0, seq = 0;
    };
    std::optional<Candidate> best;
    auto consider = [&best](const Candidate& c) {
        if (!best || c.active < best->active || (c.active == best->active && c.seq < best->seq)) best = c;
    };
    {
        Statement s = m_db.prepare("SELECT id, seq FROM jobs WHERE state = 'queued' AND priority = ? AND "
                                   "batch_id IS NULL ORDER BY seq LIMIT 1");
        s.bind(1, priority);
        if (s.step()) consider({s.text(0), 0, s.integer(1)});
    }
    std::string after;  // "" sorts before every batch id
    while (true) {
        std::string batchId;
        {
            Statement s = m_db.prepare("SELECT batch_id FROM jobs WHERE state = 'queued' AND priority = ? AND "
                                       "batch_id > ? ORDER BY batch_id LIMIT 1");
            s.bind(1, priority).bind(2, after);
            if (!s.step()) break;
            batchId = s.text(0);
        }
        Candidate c;
        {
            Statement s = m_db.prepare("SELECT id, seq FROM jobs WHERE state = 'queued' AND priority = ? AND "
                                       "batch_id = ? ORDER BY seq LIMIT 1");
            s.bind(1, priority).bind(2, batchId);
            s.step();
            c.jobId = s.text(0);
            c.seq = s.integer(1);
        }
        {
            Statement s = m_db.prepare("SELECT COUNT(*) FROM jobs WHERE batch_id = ? AND state IN ('leased', 'running')");
            s.bind(1, batchId);
            s.step();
            c.active = s.integer(0);
        }
        consider(c);
        after = batchId;
    }
    if (!best) return std::nullopt;
    return job(best->jobId);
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

std::optional<LeaseRecord> JobStateMachine::lease(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(
        "SELECT id, job_id, worker_id, state, start_pass, created_ms, expires_ms FROM leases WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readLease(s);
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
    addEvent(l.jobId, "progress", progress);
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
        addEvent(l.jobId, "tile",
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
    if (status == LeaseStatus::kOk) addEvent(l.jobId, "tiles", event);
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
    std::vector<LeaseRecord> expired;
    {
        Statement s = m_db.prepare("SELECT id, job_id, worker_id, state, start_pass, created_ms, expires_ms "
                                   "FROM leases WHERE state = 'active' AND expires_ms <= ?");
        s.bind(1, m_clock.nowMs());
        while (s.step()) expired.push_back(readLease(s));
    }
    for (const auto& l : expired) expireLocked(l);
    t.commit();
    return int(expired.size());
}

std::vector<EventRecord> JobStateMachine::eventsAfter(const std::string& jobId, int64_t afterId, int limit) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, type, data FROM events WHERE job_id = ? AND id > ? ORDER BY id LIMIT ?");
    s.bind(1, jobId).bind(2, afterId).bind(3, int64_t(limit));
    std::vector<EventRecord> out;
    while (s.step()) out.push_back({s.integer(0), s.text(1), nlohmann::json::parse(s.text(2))});
    return out;
}

std::map<std::string, int> JobStateMachine::countByState() {
    std::lock_guard lock(m_db.mutex());
    std::map<std::string, int> out;
    for (const auto& state : states()) out[state] = 0;
    Statement s = m_db.prepare("SELECT state, COUNT(*) FROM jobs GROUP BY state");
    while (s.step()) out[s.text(0)] = int(s.integer(1));
    return out;
}

std::vector<LeaseRecord> JobStateMachine::activeLeaseList() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, job_id, worker_id, state, start_pass, created_ms, expires_ms "
                               "FROM leases WHERE state = 'active'");
    std::vector<LeaseRecord> out;
    while (s.step()) out.push_back(readLease(s));
    return out;
}

int JobStateMachine::activeLeases() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT COUNT(*) FROM leases WHERE state = 'active'");
    s.step();
    return int(s.integer(0));
}

}  // namespace pf::server
