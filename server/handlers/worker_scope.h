// What a worker token reaches (issue 16): the workers its group registered, their
// leases, and the scene of a lease its group holds now (worker_tokens.h). Anything
// else is 404 for it, worded as for one that does not exist, so a worker cannot tell
// another group's lease from none; a worker id of another group in a lease request is
// 422 unknown_worker, as for an unregistered one.
#pragma once

#include <string>

#include <httplib.h>

#include "jobs/transitions.h"
#include "router.h"

namespace pf::server {

// The path's lease id when a worker of the caller's group holds (or held) that lease;
// 404 "no such lease" otherwise. Whether it is still live is the caller's next check.
std::string heldLeaseId(Context& ctx, const httplib::Request& req);
// Returns for kOk; otherwise throws what the worker is told: 404 no such lease, 410
// expired (the job went back to the queue), 409 moved on or cancelled.
void requireLive(LeaseStatus status);
// Whether the worker id names a worker the caller's group registered.
bool groupWorker(Context& ctx, const Caller& caller, const std::string& workerId);
// Whether a worker caller may download the scene: a worker of its group holds a live
// lease on a job of that scene now.
bool workerMayFetchScene(Context& ctx, const Caller& caller, const std::string& sceneId);

}  // namespace pf::server
