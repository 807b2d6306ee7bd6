// JobRepository: leases, the fair scheduler's queries and the workers' failure counts
// (job_repository.h, "Leases", "Fair leasing", "Workers' lease failures").
#include "jobs/job_repository.h"

#include "jobs/job_rows.h"

namespace pf::server {

using namespace sql;

// ---- Leases ----

std::optional<LeaseRecord> JobRepository::lease(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kLeaseColumns + " FROM leases WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readLease(s);
}

int JobRepository::activeLeases() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT COUNT(*) FROM leases WHERE state = 'active'");
    s.step();
    return int(s.integer(0));
}

std::vector<LeaseRecord> JobRepository::activeLeaseList() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kLeaseColumns + " FROM leases WHERE state = 'active'");
    std::vector<LeaseRecord> out;
    while (s.step()) out.push_back(readLease(s));
    return out;
}

std::vector<LeaseRecord> JobRepository::expiredLeases(int64_t nowMs) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kLeaseColumns +
                               " FROM leases WHERE state = 'active' AND expires_ms <= ?");
    s.bind(1, nowMs);
    std::vector<LeaseRecord> out;
    while (s.step()) out.push_back(readLease(s));
    return out;
}

void JobRepository::insertLease(const LeaseRecord& l) {
    m_db.execute("INSERT INTO leases(id, job_id, worker_id, state, start_pass, created_ms, expires_ms) "
                 "VALUES (?, ?, ?, ?, ?, ?, ?)",
                 {l.id, l.jobId, l.workerId, sqlName(l.state), int64_t(l.startPass), l.createdMs, l.expiresMs});
}

void JobRepository::setLeaseState(const std::string& leaseId, LeaseState state) {
    m_db.execute("UPDATE leases SET state = ? WHERE id = ?", {sqlName(state), leaseId});
}

void JobRepository::setLeaseExpiry(const std::string& leaseId, int64_t expiresMs) {
    m_db.execute("UPDATE leases SET expires_ms = ? WHERE id = ?", {expiresMs, leaseId});
}

void JobRepository::cancelActiveLeases(const std::string& jobId) {
    m_db.execute("UPDATE leases SET state = ? WHERE job_id = ? AND state = ?",
                 {sqlName(LeaseState::kCancelled), jobId, sqlName(LeaseState::kActive)});
}

// ---- Fair leasing ----

std::optional<int> JobRepository::topQueuedPriority() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT priority FROM jobs WHERE state = 'queued' ORDER BY priority DESC LIMIT 1");
    if (!s.step()) return std::nullopt;
    return int(s.integer(0));
}

std::optional<std::pair<std::string, int64_t>> JobRepository::oldestQueuedLoneJob(int priority) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, seq FROM jobs WHERE state = 'queued' AND priority = ? AND "
                               "batch_id IS NULL ORDER BY seq LIMIT 1");
    s.bind(1, int64_t(priority));
    if (!s.step()) return std::nullopt;
    return std::make_pair(s.text(0), s.integer(1));
}

std::optional<std::string> JobRepository::nextQueuedBatch(int priority, const std::string& after) {
    std::lock_guard lock(m_db.mutex());
    // Skips from one batch id to the next through the index jobs_queue_batch.
    Statement s = m_db.prepare("SELECT batch_id FROM jobs WHERE state = 'queued' AND priority = ? AND "
                               "batch_id > ? ORDER BY batch_id LIMIT 1");
    s.bind(1, int64_t(priority)).bind(2, after);
    if (!s.step()) return std::nullopt;
    return s.text(0);
}

std::optional<std::pair<std::string, int64_t>> JobRepository::oldestQueuedBatchJob(int priority,
                                                                                   const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, seq FROM jobs WHERE state = 'queued' AND priority = ? AND "
                               "batch_id = ? ORDER BY seq LIMIT 1");
    s.bind(1, int64_t(priority)).bind(2, batchId);
    if (!s.step()) return std::nullopt;
    return std::make_pair(s.text(0), s.integer(1));
}

int JobRepository::activeBatchJobs(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT COUNT(*) FROM jobs WHERE batch_id = ? AND state IN ('leased', 'running')");
    s.bind(1, batchId);
    s.step();
    return int(s.integer(0));
}

// ---- Workers' lease failures ----

std::optional<int64_t> JobRepository::quarantinedUntil(const std::string& workerId, int64_t nowMs) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT quarantined_until_ms FROM workers WHERE id = ?");
    s.bind(1, workerId);
    if (!s.step() || s.isNull(0) || s.integer(0) <= nowMs) return std::nullopt;
    return s.integer(0);
}

void JobRepository::recordWorkerFailure(const std::string& workerId, int limit, int64_t until) {
    m_db.execute("UPDATE workers SET failures = failures + 1, consecutive_failures = consecutive_failures + 1 "
                 "WHERE id = ?",
                 {workerId});
    m_db.execute("UPDATE workers SET quarantined_until_ms = ? WHERE id = ? AND consecutive_failures >= ?",
                 {until, workerId, int64_t(limit)});
}

void JobRepository::recordWorkerSuccess(const std::string& workerId) {
    m_db.execute("UPDATE workers SET consecutive_failures = 0 WHERE id = ?", {workerId});
}

void JobRepository::recordWorkerSeen(const std::string& workerId, int64_t nowMs) {
    m_db.execute("UPDATE workers SET last_seen_ms = ? WHERE id = ?", {nowMs, workerId});
}

bool JobRepository::enableWorker(const std::string& workerId) {
    return m_db.execute("UPDATE workers SET quarantined_until_ms = NULL, consecutive_failures = 0 WHERE id = ?",
                        {workerId}) > 0;
}

// ---- Worker groups ----

std::vector<LeaseRecord> JobRepository::activeGroupLeases(const std::string& group) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kLeaseColumns +
                               " FROM leases WHERE state = 'active' AND "
                               "worker_id IN (SELECT id FROM workers WHERE token_group = ?)");
    s.bind(1, group);
    std::vector<LeaseRecord> out;
    while (s.step()) out.push_back(readLease(s));
    return out;
}

bool JobRepository::groupLeasesScene(const std::string& group, const std::string& sceneId, int64_t nowMs) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(
        "SELECT 1 FROM leases l JOIN jobs j ON j.id = l.job_id JOIN workers w ON w.id = l.worker_id "
        "WHERE l.state = 'active' AND l.expires_ms > ? AND j.scene_id = ? AND w.token_group = ? "
        "LIMIT 1");
    s.bind(1, nowMs).bind(2, sceneId).bind(3, group);
    return s.step();
}

void JobRepository::addTokenRevocation(const std::string& fingerprint, const std::string& group, int64_t nowMs) {
    m_db.execute("INSERT OR IGNORE INTO revoked_worker_tokens(fingerprint, token_group, revoked_ms) VALUES (?, ?, ?)",
                 {fingerprint, group, nowMs});
}

std::vector<std::string> JobRepository::revokedTokenFingerprints() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT fingerprint FROM revoked_worker_tokens");
    std::vector<std::string> out;
    while (s.step()) out.push_back(s.text(0));
    return out;
}

}  // namespace pf::server
