// Fair leasing: which queued job the next lease goes to. Highest priority first;
// among equals the group (a batch, or a job on its own) with the fewest active leases;
// then the oldest. The policy is here; the queries it asks are the repository's
// (job_repository.h, "Fair leasing"). Reads only; JobStateMachine::leaseNext calls it
// inside the transaction that takes the lease.
#pragma once

#include <optional>

#include "jobs/job_repository.h"
#include "jobs/records.h"

namespace pf::server {

class FairScheduler {
public:
    explicit FairScheduler(JobRepository& repo);
    std::optional<JobRecord> next();

private:
    JobRepository& m_repo;
};

}  // namespace pf::server
