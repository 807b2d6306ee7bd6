// JobRepository: batches, their sums and summaries (job_repository.h, "Batches").
#include "jobs/job_repository.h"

#include "jobs/job_rows.h"

namespace pf::server {

using namespace sql;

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
    m_db.execute(
        "INSERT INTO batches(id, seq, scene_id, name, priority, labels, settings, frames, idempotency_key, "
        "created_ms, owner) VALUES (?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM batches), ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        {id, n.sceneId, n.name, int64_t(n.priority), n.labels.dump(), n.settings.dump(), int64_t(n.frames.size()),
         optionalText(n.idempotencyKey), nowMs, n.owner});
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

}  // namespace pf::server
