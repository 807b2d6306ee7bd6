// Worker groups (api/openapi.yaml: WorkerGroup, WorkerGroupRevocation), for the admin
// token only: the groups of the configured worker tokens (names and counts, never a
// token), and revocation. Revoking refuses the group's tokens at once (401), then ends
// its workers' leases and requeues their jobs without counting a failure
// (JobStateMachine::revokeWorkerGroup); the revocation is stored, so it outlives a
// restart. A new token for the group (restart with it) works again.
#include <cctype>

#include "handlers/api_error.h"
#include "router.h"

namespace pf::server {
namespace {

// A group name as serve_main.cpp accepts it: letters, digits, - _ . (1..64).
bool isGroupName(std::string_view name) {
    if (name.empty() || name.size() > 64) return false;
    for (char c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') return false;
    return true;
}

nlohmann::json groupJson(const WorkerTokens::Group& g) {
    return {{"name", g.name}, {"tokens", g.tokens}, {"revokedTokens", g.revoked}};
}

void revokeGroup(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string name = pathId(req, 1, isGroupName, "worker group");
    const std::vector<std::string> fingerprints = ctx.workerTokens.fingerprints(name);
    if (fingerprints.empty()) throw ApiError(404, ErrorCode::kNotFound, "no such worker group", {{"name", name}});
    // Refused first, so that no call of the group gets in while its leases are requeued
    // (a lease request already inside requeues its own lease: handlers/workers.cpp).
    ctx.workerTokens.markRevoked(fingerprints);
    const int requeued = ctx.jobs.revokeWorkerGroup(name, fingerprints);
    ctx.notifyQueue();
    nlohmann::json out = {{"group", nullptr}, {"requeuedJobs", requeued}};
    for (const auto& g : ctx.workerTokens.groups())
        if (g.name == name) out["group"] = groupJson(g);
    sendJson(res, 200, out);
}

}  // namespace

void registerWorkerTokenRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("GET", "/api/v1/worker-tokens", Scope::kAdmin, [&ctx](const auto&, auto& res) {
        nlohmann::json out = {{"groups", nlohmann::json::array()}};
        for (const auto& g : ctx.workerTokens.groups()) out["groups"].push_back(groupJson(g));
        sendJson(res, 200, out);
    });
    router.add("POST", "/api/v1/worker-tokens/{name}/revoke", Scope::kAdmin,
               [&ctx](const auto& req, auto& res) { revokeGroup(ctx, req, res); });
}

}  // namespace pf::server
