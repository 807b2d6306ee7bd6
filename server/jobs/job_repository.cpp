#include "jobs/job_repository.h"

namespace pf::server {
namespace {

const char* kJobColumns =
    "id, scene_id, name, state, priority, settings, passes_done, passes_total, checkpoint_passes, "
    "failures, error_estimate, error_message, worker_id, has_preview, has_result, created_ms, "
    "updated_ms, started_ms, finished_ms, batch_id, frame, labels, owner";

const char* kBatchColumns = "id, scene_id, name, priority, labels, settings, frames, cancelled_ms, created_ms, owner";

// The SQL boundary of the state enums: a name the file holds that no enum knows is
// damage (or a newer schema), reported, never read as some default state.
JobState jobStateFromSql(const std::string& name) {
    if (auto s = api::parseJobState(name)) return *s;
    throw StoreError("JobRepository: jobs.state '" + name + "' is no job state");
}

LeaseState leaseStateFromSql(const std::string& name) {
    if (auto s = parseLeaseState(name)) return *s;
    throw StoreError("JobRepository: leases.state '" + name + "' is no lease state");
}

std::string sqlName(JobState s) { return std::string(api::toString(s)); }
std::string sqlName(LeaseState s) { return std::string(toString(s)); }

SqlValue optionalText(const std::string& v) { return v.empty() ? SqlValue(nullptr) : SqlValue(v); }
SqlValue optionalReal(std::optional<double> v) { return v ? SqlValue(*v) : SqlValue(nullptr); }

JobRecord readJob(const Statement& s) {
    JobRecord j;
    j.id = s.text(0);
    j.sceneId = s.text(1);
    j.name = s.text(2);
    j.state = jobStateFromSql(s.text(3));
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

const char* kLeaseColumns = "id, job_id, worker_id, state, start_pass, created_ms, expires_ms";

LeaseRecord readLease(const Statement& s) {
    LeaseRecord l;
    l.id = s.text(0);
    l.jobId = s.text(1);
    l.workerId = s.text(2);
    l.state = leaseStateFromSql(s.text(3));
    l.startPass = int(s.integer(4));
    l.createdMs = s.integer(5);
    l.expiresMs = s.integer(6);
    return l;
}

std::map<JobState, int> zeroCounts() {
    std::map<JobState, int> out;
    for (JobState s : api::kAllJobStates) out[s] = 0;
    return out;
}

// A batch's state and end from its counts: no end while a frame is live.
void finishSummary(BatchSummary& b, int total, std::optional<int64_t> finishedMs) {
    b.state = batchState(b.counts, total);
    const bool live = b.state == BatchState::kQueued || b.state == BatchState::kRunning;
    b.finishedMs = live ? std::nullopt : finishedMs;
}

}  // namespace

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
    Statement s = m_db.prepare("SELECT COUNT(*) FROM jobs WHERE owner = ? AND state IN ('queued', 'leased', 'running')");
    s.bind(1, owner);
    s.step();
    return int(s.integer(0));
}

void JobRepository::insertJob(const std::string& id, const NewJob& n, int64_t nowMs) {
    m_db.execute("INSERT INTO jobs(id, seq, scene_id, name, priority, settings, state, passes_total, "
                 "idempotency_key, created_ms, updated_ms, batch_id, frame, labels, owner) "
                 "VALUES (?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM jobs), ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                 {id, n.sceneId, n.name, int64_t(n.priority), n.settings.dump(), sqlName(JobState::kQueued),
                  int64_t(n.passesTotal), optionalText(n.idempotencyKey), nowMs, nowMs, optionalText(n.batchId),
                  n.frame ? SqlValue(int64_t(*n.frame)) : SqlValue(nullptr), n.labels.dump(), n.owner});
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

// ---- Batches ----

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

void JobRepository::insertBatch(const std::string& id, const NewBatch& n, int64_t nowMs) {
    m_db.execute("INSERT INTO batches(id, seq, scene_id, name, priority, labels, settings, frames, idempotency_key, "
                 "created_ms, owner) VALUES (?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM batches), ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                 {id, n.sceneId, n.name, int64_t(n.priority), n.labels.dump(), n.settings.dump(),
                  int64_t(n.frames.size()), optionalText(n.idempotencyKey), nowMs, n.owner});
}

void JobRepository::addToBatch(const std::string& batchId, JobState state, int count, int64_t passes) {
    // The column name is the state's own, from the enum, never from a request.
    const std::string column = "n_" + sqlName(state);
    m_db.execute("UPDATE batches SET " + column + " = " + column + " + ?, passes_done = passes_done + ? WHERE id = ?",
                 {int64_t(count), passes, batchId});
}

void JobRepository::addToBatchPassesTotal(const std::string& batchId, int64_t passes) {
    m_db.execute("UPDATE batches SET passes_total = passes_total + ? WHERE id = ?", {passes, batchId});
}

void JobRepository::moveBatchFrame(const std::string& batchId, JobState from, JobState to, int64_t passesDelta,
                                   int64_t nowMs) {
    addToBatch(batchId, from, -1, 0);
    addToBatch(batchId, to, 1, passesDelta);
    const int64_t final = api::isFinished(to), running = to == JobState::kRunning;
    m_db.execute("UPDATE batches SET started_ms = CASE WHEN ? THEN COALESCE(started_ms, ?) ELSE started_ms END, "
                 "finished_ms = CASE WHEN ? THEN MAX(COALESCE(finished_ms, 0), ?) ELSE finished_ms END WHERE id = ?",
                 {running, nowMs, final, nowMs, batchId});
}

void JobRepository::setBatchCancelled(const std::string& batchId, int64_t nowMs) {
    m_db.execute("UPDATE batches SET cancelled_ms = ? WHERE id = ?", {nowMs, batchId});
}

void JobRepository::deleteBatch(const std::string& batchId) {
    m_db.execute("DELETE FROM leases WHERE job_id IN (SELECT id FROM jobs WHERE batch_id = ?)", {batchId});
    m_db.execute("DELETE FROM events WHERE job_id IN (SELECT id FROM jobs WHERE batch_id = ?) OR job_id = ?",
                 {batchId, batchId});
    m_db.execute("DELETE FROM jobs WHERE batch_id = ?", {batchId});
    m_db.execute("DELETE FROM batches WHERE id = ?", {batchId});
}

BatchSummary JobRepository::batchSummary(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    BatchSummary b;
    b.counts = zeroCounts();
    // The columns n_<state> in api::kAllJobStates order, then the sums.
    std::string sql = "SELECT ";
    for (JobState state : api::kAllJobStates) sql += "n_" + sqlName(state) + ", ";
    sql += "passes_done, passes_total, started_ms, finished_ms FROM batches WHERE id = ?";
    Statement s = m_db.prepare(sql);
    s.bind(1, batchId);
    int total = 0;
    std::optional<int64_t> finished;
    if (s.step()) {
        int column = 0;
        for (JobState state : api::kAllJobStates) {
            b.counts[state] = int(s.integer(column++));
            total += b.counts[state];
        }
        b.passesDone = s.integer(column++);
        b.passesTotal = s.integer(column++);
        if (!s.isNull(column)) b.startedMs = s.integer(column);
        ++column;
        if (!s.isNull(column)) finished = s.integer(column);
    }
    finishSummary(b, total, finished);
    return b;
}

BatchSummary JobRepository::recountedBatchSummary(const std::string& batchId) {
    std::lock_guard lock(m_db.mutex());
    BatchSummary b;
    b.counts = zeroCounts();
    Statement s = m_db.prepare("SELECT state, COUNT(*), SUM(passes_done), SUM(passes_total), MIN(started_ms), "
                               "MAX(finished_ms) FROM jobs WHERE batch_id = ? GROUP BY state");
    s.bind(1, batchId);
    int total = 0;
    std::optional<int64_t> finished;
    while (s.step()) {
        const JobState state = jobStateFromSql(s.text(0));
        b.counts[state] = int(s.integer(1));
        total += int(s.integer(1));
        // A done frame counts all its passes (transitions.h: countedPasses).
        b.passesDone += state == JobState::kDone ? s.integer(3) : s.integer(2);
        b.passesTotal += s.integer(3);
        if (!s.isNull(4) && (!b.startedMs || s.integer(4) < *b.startedMs)) b.startedMs = s.integer(4);
        if (!s.isNull(5) && (!finished || s.integer(5) > *finished)) finished = s.integer(5);
    }
    finishSummary(b, total, finished);
    return b;
}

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

}  // namespace pf::server
