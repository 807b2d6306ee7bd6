#include "handlers/worker_scope.h"

#include "handlers/api_error.h"
#include "store/ids.h"

namespace pf::server {

std::string heldLeaseId(Context& ctx, const httplib::Request& req) {
    const std::string id = pathId(req, 1, isLeaseId, "lease");
    const std::optional<LeaseRecord> lease = ctx.jobs.lease(id);
    if (!lease || !groupWorker(ctx, ctx.caller(req), lease->workerId))
        throw ApiError(404, ErrorCode::kNotFound, "no such lease");
    return id;
}

void requireLive(LeaseStatus status) {
    switch (status) {
        case LeaseStatus::kOk: return;
        case LeaseStatus::kUnknown: throw ApiError(404, ErrorCode::kNotFound, "no such lease");
        case LeaseStatus::kExpired:
            throw ApiError(410, ErrorCode::kLeaseExpired, "the lease expired; the job went back to the queue");
        case LeaseStatus::kMovedOn: throw ApiError(409, ErrorCode::kLeaseEnded, "the lease is no longer active");
        case LeaseStatus::kCancelled: throw ApiError(409, ErrorCode::kJobCancelled, "the job was cancelled");
    }
}

bool groupWorker(Context& ctx, const Caller& caller, const std::string& workerId) {
    if (!caller.worker) return false;
    const std::optional<WorkerRecord> worker = ctx.catalog.worker(workerId);
    return worker && caller.inGroup(worker->group);  // inGroup: any group under --no-auth
}

bool workerMayFetchScene(Context& ctx, const Caller& caller, const std::string& sceneId) {
    if (!caller.worker) return false;
    return caller.everyGroup || ctx.jobs.groupLeasesScene(caller.workerGroup, sceneId);
}

}  // namespace pf::server
