// Fair leasing: which queued job the next lease goes to. Highest priority first;
// among equals the group (a batch, or a job on its own) with the fewest active leases;
// then the oldest. Reads only; JobStateMachine::leaseNext calls it inside the
// transaction that takes the lease.
#pragma once

#include <optional>

#include "jobs/job_repository.h"
#include "jobs/records.h"
#include "store/database.h"

namespace pf::server {

class FairScheduler {
public:
    FairScheduler(Database& db, JobRepository& repo);
    std::optional<JobRecord> next();

private:
    Database& m_db;
    JobRepository& m_repo;
};

}  // namespace pf::server
