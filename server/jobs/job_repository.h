// The job store's reads: jobs, batches, leases and events out of SQLite into records
// (records.h). No lifecycle decision is made here (transitions.h) and nothing is
// written; JobStateMachine runs these inside its transactions too (the store's mutex
// is recursive).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "jobs/records.h"
#include "store/database.h"

namespace pf::server {

// The wire names of api::JobState, in its order.
const std::vector<std::string>& stateNames();

class JobRepository {
public:
    explicit JobRepository(Database& db);

    std::optional<JobRecord> job(const std::string& id);
    // owner empty: every owner's jobs.
    std::vector<JobRecord> list(const std::string& state, int limit, int offset, const std::string& owner = "");
    std::vector<JobRecord> list(const JobFilter& filter, int limit, int offset);
    std::optional<BatchRecord> batch(const std::string& id);
    std::vector<BatchRecord> listBatches(int limit, int offset, const std::string& owner = "");  // owner empty: all
    std::vector<JobRecord> batchJobs(const std::string& batchId);  // in frame order
    std::optional<LeaseRecord> lease(const std::string& id);
    std::vector<EventRecord> eventsAfter(const std::string& jobId, int64_t afterId, int limit = 500);
    std::map<std::string, int> countByState();
    int activeLeases();
    std::vector<LeaseRecord> activeLeaseList();
    // Active leases whose expiry is at or before nowMs.
    std::vector<LeaseRecord> expiredLeases(int64_t nowMs);
    // The batch's queued, leased and running jobs, in frame order.
    std::vector<JobRecord> liveBatchJobs(const std::string& batchId);
    // The id of the job or batch (table) made with this idempotency key; none for "".
    std::optional<std::string> idByIdempotencyKey(const char* table, const std::string& key);

private:
    Database& m_db;
};

}  // namespace pf::server
