#include "jobs/scheduler.h"

namespace pf::server {

FairScheduler::FairScheduler(Database& db, JobRepository& repo) : m_db(db), m_repo(repo) {}

std::optional<JobRecord> FairScheduler::next() {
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
    return m_repo.job(best->jobId);
}

}  // namespace pf::server
