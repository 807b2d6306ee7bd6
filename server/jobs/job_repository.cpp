#include "jobs/job_repository.h"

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

LeaseRecord readLease(const Statement& s) {
    return {s.text(0), s.text(1), s.text(2), s.text(3), int(s.integer(4)), s.integer(5), s.integer(6)};
}

}  // namespace

const std::vector<std::string>& stateNames() {
    static const std::vector<std::string> k = [] {
        std::vector<std::string> out;
        for (JobState s : api::kAllJobStates) out.emplace_back(api::toString(s));
        return out;
    }();
    return k;
}

JobRepository::JobRepository(Database& db) : m_db(db) {}

std::optional<std::string> JobRepository::idByIdempotencyKey(const char* table, const std::string& key) {
    if (key.empty()) return std::nullopt;
    // table is "jobs" or "batches", from this file, never from a request.
    Statement s = m_db.prepare(std::string("SELECT id FROM ") + table + " WHERE idempotency_key = ?");
    s.bind(1, key);
    if (!s.step()) return std::nullopt;
    return s.text(0);
}

std::optional<BatchRecord> JobRepository::batch(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kBatchColumns + " FROM batches WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readBatch(s);
}

std::vector<BatchRecord> JobRepository::listBatches(int limit, int offset, const std::string& owner) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kBatchColumns +
                               " FROM batches WHERE (? = '' OR owner = ?) ORDER BY seq DESC LIMIT ? OFFSET ?");
    s.bind(1, owner).bind(2, owner).bind(3, int64_t(limit)).bind(4, int64_t(offset));
    std::vector<BatchRecord> out;
    while (s.step()) out.push_back(readBatch(s));
    return out;
}

std::vector<JobRecord> JobRepository::batchJobs(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE batch_id = ? ORDER BY frame");
    s.bind(1, batchId);
    std::vector<JobRecord> out;
    while (s.step()) out.push_back(readJob(s));
    return out;
}

std::optional<JobRecord> JobRepository::job(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readJob(s);
}

std::vector<JobRecord> JobRepository::list(const std::string& state, int limit, int offset, const std::string& owner) {
    JobFilter filter;
    filter.state = state;
    filter.owner = owner;
    return list(filter, limit, offset);
}

std::vector<JobRecord> JobRepository::list(const JobFilter& filter, int limit, int offset) {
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

std::optional<LeaseRecord> JobRepository::lease(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(
        "SELECT id, job_id, worker_id, state, start_pass, created_ms, expires_ms FROM leases WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readLease(s);
}

std::vector<EventRecord> JobRepository::eventsAfter(const std::string& jobId, int64_t afterId, int limit) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, type, data FROM events WHERE job_id = ? AND id > ? ORDER BY id LIMIT ?");
    s.bind(1, jobId).bind(2, afterId).bind(3, int64_t(limit));
    std::vector<EventRecord> out;
    while (s.step()) out.push_back({s.integer(0), s.text(1), nlohmann::json::parse(s.text(2))});
    return out;
}

std::map<std::string, int> JobRepository::countByState() {
    std::lock_guard lock(m_db.mutex());
    std::map<std::string, int> out;
    for (const auto& state : stateNames()) out[state] = 0;
    Statement s = m_db.prepare("SELECT state, COUNT(*) FROM jobs GROUP BY state");
    while (s.step()) out[s.text(0)] = int(s.integer(1));
    return out;
}

std::vector<LeaseRecord> JobRepository::activeLeaseList() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, job_id, worker_id, state, start_pass, created_ms, expires_ms "
                               "FROM leases WHERE state = 'active'");
    std::vector<LeaseRecord> out;
    while (s.step()) out.push_back(readLease(s));
    return out;
}

int JobRepository::activeLeases() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT COUNT(*) FROM leases WHERE state = 'active'");
    s.step();
    return int(s.integer(0));
}

std::vector<LeaseRecord> JobRepository::expiredLeases(int64_t nowMs) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, job_id, worker_id, state, start_pass, created_ms, expires_ms "
                               "FROM leases WHERE state = 'active' AND expires_ms <= ?");
    s.bind(1, nowMs);
    std::vector<LeaseRecord> out;
    while (s.step()) out.push_back(readLease(s));
    return out;
}

std::vector<JobRecord> JobRepository::liveBatchJobs(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns +
                               " FROM jobs WHERE batch_id = ? AND state IN ('queued', 'leased', 'running') "
                               "ORDER BY frame");
    s.bind(1, batchId);
    std::vector<JobRecord> out;
    while (s.step()) out.push_back(readJob(s));
    return out;
}

}  // namespace pf::server
