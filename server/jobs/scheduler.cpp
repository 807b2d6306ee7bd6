#include "jobs/scheduler.h"

#include <cstdint>
#include <string>

namespace pf::server {

FairScheduler::FairScheduler(JobRepository& repo) : m_repo(repo) {}

std::optional<JobRecord> FairScheduler::next() {
    const std::optional<int> priority = m_repo.topQueuedPriority();
    if (!priority) return std::nullopt;
    // Candidates: the oldest lone job (its group has no active lease: it is queued) and
    // the oldest queued job of each batch at this priority, one batch id after the other.
    struct Candidate {
        std::string jobId;
        int64_t active = 0, seq = 0;
    };
    std::optional<Candidate> best;
    auto consider = [&best](const Candidate& c) {
        if (!best || c.active < best->active || (c.active == best->active && c.seq < best->seq)) best = c;
    };
    if (auto lone = m_repo.oldestQueuedLoneJob(*priority)) consider({lone->first, 0, lone->second});
    std::string after;  // "" sorts before every batch id
    while (std::optional<std::string> batchId = m_repo.nextQueuedBatch(*priority, after)) {
        // nextQueuedBatch found a queued job of this batch at this priority, in the same
        // transaction, so there is an oldest one.
        const auto oldest = m_repo.oldestQueuedBatchJob(*priority, *batchId);
        if (oldest) consider({oldest->first, m_repo.activeBatchJobs(*batchId), oldest->second});
        after = *batchId;
    }
    if (!best) return std::nullopt;
    return m_repo.job(best->jobId);
}

}  // namespace pf::server
