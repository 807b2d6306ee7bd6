#include "jobs/job_repository.h"

#include "jobs/job_rows.h"

namespace pf::server {

using namespace sql;

JobRepository::JobRepository(Database& db) : m_db(db) {}

// ---- Jobs ----

std::optional<JobRecord> JobRepository::job(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readJob(s);
}

std::vector<JobRecord> JobRepository::list(const JobFilter& filter, int limit, int offset) {
    std::lock_guard lock(m_db.mutex());
    // Label keys are checked (labels.h) to be plain, so the quoted JSON path is safe;
    // it is bound as a parameter all the same.
    std::string sql = std::string("SELECT ") + kJobColumns +
                      " FROM jobs WHERE (? = '' OR state = ?) AND (? = '' OR batch_id = ?) AND (? = '' OR owner = ?)";
    for (size_t i = 0; i < filter.labels.size(); ++i) sql += " AND json_extract(labels, ?) = ?";
    sql += " ORDER BY seq DESC LIMIT ? OFFSET ?";
    Statement s = m_db.prepare(sql);
    int n = 0;
    auto next = [&n] { return ++n; };  // one bind a statement: the placeholders in order
    const std::string state = filter.state ? sqlName(*filter.state) : "";
    for (const std::string* v : {&state, &state, &filter.batchId, &filter.batchId, &filter.owner, &filter.owner})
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

std::vector<JobRecord> JobRepository::batchJobs(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE batch_id = ? ORDER BY frame");
    s.bind(1, batchId);
    std::vector<JobRecord> out;
    while (s.step()) out.push_back(readJob(s));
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

std::vector<std::string> JobRepository::batchJobIds(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id FROM jobs WHERE batch_id = ? ORDER BY frame");
    s.bind(1, batchId);
    std::vector<std::string> ids;
    while (s.step()) ids.push_back(s.text(0));
    return ids;
}

std::map<JobState, int> JobRepository::countByState() {
    std::lock_guard lock(m_db.mutex());
    std::map<JobState, int> out = zeroCounts();
    Statement s = m_db.prepare("SELECT state, COUNT(*) FROM jobs GROUP BY state");
    while (s.step()) out[jobStateFromSql(s.text(0))] = int(s.integer(1));
    return out;
}

int JobRepository::countQueued() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT COUNT(*) FROM jobs WHERE state = 'queued'");
    s.step();
    return int(s.integer(0));
}

int JobRepository::countLive(const std::string& owner) {
    std::lock_guard lock(m_db.mutex());
    Statement s =
        m_db.prepare("SELECT COUNT(*) FROM jobs WHERE owner = ? AND state IN ('queued', 'leased', 'running')");
    s.bind(1, owner);
    s.step();
    return int(s.integer(0));
}

void JobRepository::insertJob(const std::string& id, const NewJob& n, int64_t nowMs) {
    m_db.execute("INSERT INTO jobs(id, seq, scene_id, name, priority, settings, state, passes_total, "
                 "idempotency_key, created_ms, updated_ms, batch_id, frame, labels, owner, interactive) "
                 "VALUES (?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM jobs), ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                 {id, n.sceneId, n.name, int64_t(n.priority), n.settings.dump(), sqlName(JobState::kQueued),
                  int64_t(n.passesTotal), optionalText(n.idempotencyKey), nowMs, nowMs, optionalText(n.batchId),
                  n.frame ? SqlValue(int64_t(*n.frame)) : SqlValue(nullptr), n.labels.dump(), n.owner,
                  int64_t(n.interactive)});
}

int JobRepository::setCamera(const std::string& jobId, const nlohmann::json& camera, int64_t nowMs) {
    m_db.execute("UPDATE jobs SET camera = ?, camera_version = camera_version + 1, updated_ms = ? WHERE id = ?",
                 {camera.dump(), nowMs, jobId});
    auto j = job(jobId);
    return j ? j->cameraVersion : 0;
}

void JobRepository::setJobState(const std::string& jobId, JobState state, int64_t nowMs) {
    const int64_t final = api::isFinished(state), running = state == JobState::kRunning;
    m_db.execute("UPDATE jobs SET state = ?, updated_ms = ?, finished_ms = CASE WHEN ? THEN ? ELSE finished_ms END, "
                 "started_ms = CASE WHEN ? AND started_ms IS NULL THEN ? ELSE started_ms END WHERE id = ?",
                 {sqlName(state), nowMs, final, nowMs, running, nowMs, jobId});
}

void JobRepository::setJobWorker(const std::string& jobId, const std::string& workerId) {
    m_db.execute("UPDATE jobs SET worker_id = ? WHERE id = ?", {optionalText(workerId), jobId});
}

void JobRepository::recordProgress(const std::string& jobId, int passes, std::optional<double> errorEstimate,
                                   int64_t nowMs) {
    m_db.execute("UPDATE jobs SET passes_done = ?, error_estimate = ?, updated_ms = ? WHERE id = ?",
                 {int64_t(passes), optionalReal(errorEstimate), nowMs, jobId});
}

void JobRepository::recordCheckpoint(const std::string& jobId, int passes) {
    m_db.execute("UPDATE jobs SET checkpoint_passes = ? WHERE id = ?", {int64_t(passes), jobId});
}

void JobRepository::markPreview(const std::string& jobId) {
    m_db.execute("UPDATE jobs SET has_preview = 1 WHERE id = ?", {jobId});
}

void JobRepository::recordResult(const std::string& jobId, int passes, std::optional<double> errorEstimate) {
    m_db.execute("UPDATE jobs SET has_result = 1, passes_done = ?, error_estimate = ? WHERE id = ?",
                 {int64_t(passes), optionalReal(errorEstimate), jobId});
}

void JobRepository::recordFailure(const std::string& jobId, int failures, const std::string& message) {
    m_db.execute("UPDATE jobs SET failures = ?, error_message = ?, worker_id = NULL WHERE id = ?",
                 {int64_t(failures), message, jobId});
}

void JobRepository::deleteJob(const std::string& jobId) {
    m_db.execute("DELETE FROM leases WHERE job_id = ?", {jobId});
    m_db.execute("DELETE FROM events WHERE job_id = ?", {jobId});
    m_db.execute("DELETE FROM jobs WHERE id = ?", {jobId});
}

std::optional<std::string> JobRepository::jobIdByIdempotencyKey(const std::string& key) {
    if (key.empty()) return std::nullopt;
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id FROM jobs WHERE idempotency_key = ?");
    s.bind(1, key);
    if (!s.step()) return std::nullopt;
    return s.text(0);
}

std::optional<std::string> JobRepository::batchIdByIdempotencyKey(const std::string& key) {
    if (key.empty()) return std::nullopt;
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id FROM batches WHERE idempotency_key = ?");
    s.bind(1, key);
    if (!s.step()) return std::nullopt;
    return s.text(0);
}

// ---- Events ----

void JobRepository::addEvent(const std::string& jobId, api::EventType type, const nlohmann::json& data,
                             int64_t nowMs) {
    m_db.execute("INSERT INTO events(job_id, type, data, created_ms) VALUES (?, ?, ?, ?)",
                 {jobId, std::string(api::toString(type)), data.dump(), nowMs});
}

std::vector<EventRecord> JobRepository::eventsAfter(const std::string& jobId, int64_t afterId, int limit) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, type, data FROM events WHERE job_id = ? AND id > ? ORDER BY id LIMIT ?");
    s.bind(1, jobId).bind(2, afterId).bind(3, int64_t(limit));
    std::vector<EventRecord> out;
    while (s.step()) out.push_back({s.integer(0), s.text(1), nlohmann::json::parse(s.text(2))});
    return out;
}

}  // namespace pf::server
