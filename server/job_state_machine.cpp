#include "job_state_machine.h"

#include "store/ids.h"

namespace pf::server {
namespace {

const char* kJobColumns =
    "id, scene_id, name, state, priority, settings, passes_done, passes_total, checkpoint_passes, "
    "failures, error_estimate, error_message, worker_id, has_preview, has_result, created_ms, "
    "updated_ms, started_ms, finished_ms, owner";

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
    j.owner = s.text(19);
    return j;
}

LeaseRecord readLease(const Statement& s) {
    return {s.text(0), s.text(1), s.text(2), s.text(3), int(s.integer(4)), s.integer(5), s.integer(6)};
}

SqlValue optionalReal(std::optional<double> v) { return v ? SqlValue(*v) : SqlValue(nullptr); }

}  // namespace

const std::vector<std::string>& JobStateMachine::states() {
    static const std::vector<std::string> k = {"queued", "leased", "running", "done", "failed", "cancelled"};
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
    const bool final = state == "done" || state == "failed" || state == "cancelled";
    m_db.execute("UPDATE jobs SET state = ?, updated_ms = ?, finished_ms = CASE WHEN ? THEN ? ELSE finished_ms END, "
                 "started_ms = CASE WHEN ? = 'running' AND started_ms IS NULL THEN ? ELSE started_ms END WHERE id = ?",
                 {state, now, int64_t(final), now, state, now, job.id});
    nlohmann::json data = {{"state", state}, {"previous", job.state}};
    if (extra.is_object()) data.update(extra);
    addEvent(job.id, "state", data);
}

std::pair<JobRecord, bool> JobStateMachine::create(const NewJob& n) {
    Transaction t(m_db);
    if (!n.idempotencyKey.empty()) {
        Statement s = m_db.prepare("SELECT id FROM jobs WHERE idempotency_key = ?");
        s.bind(1, n.idempotencyKey);
        if (s.step()) {
            const std::string id = s.text(0);
            t.commit();
            return {*job(id), false};
        }
    }
    auto count = [this](const char* sql, const std::string& owner) {
        Statement s = m_db.prepare(sql);
        if (!owner.empty()) s.bind(1, owner);
        s.step();
        return s.integer(0);
    };
    if (n.maxQueued > 0 && count("SELECT COUNT(*) FROM jobs WHERE state = 'queued'", "") >= n.maxQueued)
        throw JobLimitError(true, n.maxQueued);
    if (n.maxActiveForOwner > 0 &&
        count("SELECT COUNT(*) FROM jobs WHERE owner = ? AND state IN ('queued', 'leased', 'running')", n.owner) >=
            n.maxActiveForOwner)
        throw JobLimitError(false, n.maxActiveForOwner);
    const std::string id = newJobId();
    const int64_t now = m_clock.nowMs();
    m_db.execute("INSERT INTO jobs(id, seq, scene_id, name, priority, settings, state, passes_total, "
                 "idempotency_key, created_ms, updated_ms, owner) "
                 "VALUES (?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM jobs), ?, ?, ?, ?, 'queued', ?, ?, ?, ?, ?)",
                 {id, n.sceneId, n.name, int64_t(n.priority), n.settings.dump(), int64_t(n.passesTotal),
                  n.idempotencyKey.empty() ? SqlValue(nullptr) : SqlValue(n.idempotencyKey), now, now, n.owner});
    addEvent(id, "state", {{"state", "queued"}});
    t.commit();
    return {*job(id), true};
}

std::optional<JobRecord> JobStateMachine::job(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readJob(s);
}

std::vector<JobRecord> JobStateMachine::list(const std::string& state, int limit, int offset, const std::string& owner) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns +
                               " FROM jobs WHERE (? = '' OR state = ?) AND (? = '' OR owner = ?) "
                               "ORDER BY seq DESC LIMIT ? OFFSET ?");
    s.bind(1, state).bind(2, state).bind(3, owner).bind(4, owner).bind(5, int64_t(limit)).bind(6, int64_t(offset));
    std::vector<JobRecord> out;
    while (s.step()) out.push_back(readJob(s));
    return out;
}

std::optional<std::pair<LeaseRecord, JobRecord>> JobStateMachine::leaseNext(const std::string& workerId) {
    Transaction t(m_db);
    std::optional<JobRecord> next;
    {
        Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns +
                                   " FROM jobs WHERE state = 'queued' ORDER BY priority DESC, seq LIMIT 1");
        if (s.step()) next = readJob(s);
    }
    if (!next) return std::nullopt;
    const int64_t now = m_clock.nowMs();
    LeaseRecord lease{newLeaseId(), next->id, workerId, "active", next->checkpointPasses, now, now + m_options.leaseMs};
    m_db.execute("INSERT INTO leases(id, job_id, worker_id, state, start_pass, created_ms, expires_ms) "
                 "VALUES (?, ?, ?, 'active', ?, ?, ?)",
                 {lease.id, lease.jobId, workerId, int64_t(lease.startPass), now, lease.expiresMs});
    m_db.execute("UPDATE jobs SET worker_id = ? WHERE id = ?", {workerId, next->id});
    setState(*next, "leased", {{"worker", workerId}, {"lease", lease.id}, {"resumeFromPass", lease.startPass}});
    t.commit();
    return std::make_pair(lease, *job(next->id));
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
    if (l->state == "cancelled") return LeaseStatus::kCancelled;
    if (l->state == "expired") return LeaseStatus::kExpired;
    if (l->state != "active") return LeaseStatus::kMovedOn;
    if (l->expiresMs <= m_clock.nowMs()) {
        expireLocked(*l);
        return LeaseStatus::kExpired;
    }
    return LeaseStatus::kOk;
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
    std::optional<JobRecord> j = job(lease.jobId);
    if (j && (j->state == "leased" || j->state == "running")) failLocked(j->id, "lease " + lease.id + " expired");
}

void JobStateMachine::failLocked(const std::string& jobId, const std::string& message) {
    std::optional<JobRecord> j = job(jobId);
    const int failures = j->failures + 1;
    m_db.execute("UPDATE jobs SET failures = ?, error_message = ?, worker_id = NULL WHERE id = ?",
                 {int64_t(failures), message, jobId});
    const bool retry = failures < m_options.retryLimit;
    setState(*j, retry ? "queued" : "failed", {{"reason", message}, {"failures", failures}});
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
    if (j->state == "leased") setState(*j, "running", {{"worker", l.workerId}});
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

LeaseStatus JobStateMachine::complete(const std::string& leaseId, int passes, std::optional<double> errorEstimate) {
    Transaction t(m_db);
    LeaseRecord l;
    const LeaseStatus status = checkLocked(leaseId, &l);
    if (status != LeaseStatus::kOk) {
        t.commit();
        return status;
    }
    m_db.execute("UPDATE leases SET state = 'done' WHERE id = ?", {leaseId});
    m_db.execute("UPDATE jobs SET has_result = 1, passes_done = ?, error_estimate = ? WHERE id = ?",
                 {int64_t(passes), optionalReal(errorEstimate), l.jobId});
    setState(*job(l.jobId), "done", {{"passes", passes}});
    t.commit();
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
    m_db.execute("UPDATE workers SET failures = failures + 1 WHERE id = ?", {l.workerId});
    failLocked(l.jobId, message);
    t.commit();
    return LeaseStatus::kOk;
}

JobStateMachine::CancelResult JobStateMachine::cancel(const std::string& jobId) {
    Transaction t(m_db);
    std::optional<JobRecord> j = job(jobId);
    if (!j) return CancelResult::kNotFound;
    if (j->terminal()) return CancelResult::kAlreadyFinal;
    m_db.execute("UPDATE leases SET state = 'cancelled' WHERE job_id = ? AND state = 'active'", {jobId});
    setState(*j, "cancelled");
    t.commit();
    return CancelResult::kCancelled;
}

bool JobStateMachine::remove(const std::string& jobId) {
    Transaction t(m_db);
    if (!job(jobId)) return false;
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

int JobStateMachine::activeLeases() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT COUNT(*) FROM leases WHERE state = 'active'");
    s.step();
    return int(s.integer(0));
}

}  // namespace pf::server
