// A job's events as server-sent events (api/openapi.yaml: Event), until the job is
// finished (handlers/event_stream.h says how a stream resumes).
#include "handlers/api_error.h"
#include "handlers/event_stream.h"
#include "router.h"
#include "store/ids.h"

namespace pf::server {
namespace {

void streamEvents(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = pathId(req, 1, isJobId, "job");
    auto job = ctx.jobs.job(id);
    if (!job || !ctx.caller(req).owns(job->owner))
        throw ApiError(404, ErrorCode::kNotFound, "no such job", {{"id", id}});
    streamStoredEvents(ctx, res, id, lastEventId(req), [&ctx, id] {
        auto job = ctx.jobs.job(id);
        return !job || job->terminal();
    });
}

}  // namespace

void registerEventRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("GET", "/api/v1/jobs/{id}/events", Scope::kClient,
               [&ctx](const auto& req, auto& res) { streamEvents(ctx, req, res); });
}

}  // namespace pf::server
