// Jobs (api/openapi.yaml: JobCreate, Job, JobList; api/job_contract.h): create through
// the admission path jobs and batches share (handlers/job_requests.h), list filtered by
// state, batch and labels with pagination, read, cancel, delete, and download the latest
// preview and the result.
#include <cmath>

#include "common/error.h"
#include "handlers/api_error.h"
#include "handlers/job_requests.h"
#include "handlers/job_view.h"
#include "api/paths.h"
#include "api/render_settings.h"
#include "router.h"
#include "store/ids.h"

namespace pf::server {
namespace {

void createJob(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const api::JobCreate body = readCreateBody<api::JobCreate>(req);
    const Admission admission = admit(ctx, req, body);
    const RenderSettings settings = readSettings(body.settings);
    checkLimits(ctx.config, settings);
    checkDeviceMemory(ctx.config, admission.scene, settings);

    NewJob job = admission.record<NewJob>(body);
    job.settings = settings.toJson();
    job.passesTotal = settings.passes;
    job.interactive = body.interactive.value_or(false);
    const auto [record, created] = createWithinLimits(res, admission, [&] { return ctx.jobs.create(job); });
    if (created && record.interactive) ctx.interactive.touch(record.id, ctx.clock.nowMs(), true);
    sendCreated(ctx, res, created, api::paths::job(record.id), jobView(ctx, record).toJson());
}

void listJobs(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    JobFilter filter;
    if (req.has_param("state")) {
        filter.state = api::parseJobState(req.get_param_value("state"));
        if (!filter.state)
            throw ApiError(400, ErrorCode::kInvalidParameter,
                           "state must be one of queued, leased, running, done, failed, cancelled",
                           {{"parameter", "state"}});
    }
    filter.batchId = req.has_param("batch") ? req.get_param_value("batch") : "";
    if (!filter.batchId.empty() && !isBatchId(filter.batchId))
        throw ApiError(400, ErrorCode::kInvalidParameter, "batch must be a batch id", {{"parameter", "batch"}});
    filter.labels = labelFilters(req);
    const int limit = queryInt(req, "limit", 20, 1, 100);
    const int offset = queryInt(req, "offset", 0, 0, 1 << 30);
    const Caller caller = ctx.caller(req);
    filter.owner = caller.admin ? "" : caller.client;
    std::vector<JobRecord> jobs = ctx.jobs.list(filter, limit + 1, offset);
    nlohmann::json out = {{"jobs", nlohmann::json::array()}, {"nextOffset", nullptr}};
    for (size_t i = 0; i < jobs.size() && int(i) < limit; ++i) out["jobs"].push_back(jobView(ctx, jobs[i]).toJson());
    if (int(jobs.size()) > limit) out["nextOffset"] = offset + limit;
    sendJson(res, 200, out);
}

JobRecord findJob(Context& ctx, const httplib::Request& req) {
    const std::string id = pathId(req, 1, isJobId, "job");
    auto job = ctx.jobs.job(id);
    // Another client's job is answered exactly like a missing one: existence does not leak.
    if (!job || !ctx.caller(req).owns(job->owner))
        throw ApiError(404, ErrorCode::kNotFound, "no such job", {{"id", id}});
    return *job;
}

void serveFile(Context& ctx, const httplib::Request& req, httplib::Response& res, std::string_view name,
               const char* contentType) {
    const JobRecord job = findJob(ctx, req);
    // A result is the job's once the store recorded it (the job is done): files written
    // for an upload the store then refused (a full disk) stay invisible.
    const bool result = name == FileStore::kResultExr || name == FileStore::kResultPng;
    auto bytes = result && !job.hasResult ? std::nullopt : ctx.files.read(ctx.files.jobFile(job.id, name));
    if (!bytes)
        throw ApiError(404, ErrorCode::kNotReady, std::string(name) + " is not available yet",
                       {{"state", std::string(api::toString(job.state))}});
    res.set_content(*bytes, contentType);
}

}  // namespace

void registerJobRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("POST", "/api/v1/jobs", Scope::kClient,
               [&ctx](const auto& req, auto& res) { createJob(ctx, req, res); });
    router.add("GET", "/api/v1/jobs", Scope::kClient, [&ctx](const auto& req, auto& res) { listJobs(ctx, req, res); });
    router.add("GET", "/api/v1/jobs/{id}", Scope::kClient,
               [&ctx](const auto& req, auto& res) { sendJson(res, 200, jobView(ctx, findJob(ctx, req)).toJson()); });
    router.add("POST", "/api/v1/jobs/{id}/cancel", Scope::kClient, [&ctx](const auto& req, auto& res) {
        const JobRecord job = findJob(ctx, req);
        if (ctx.jobs.cancel(job.id) == JobStateMachine::CancelResult::kAlreadyFinal)
            throw ApiError(409, ErrorCode::kConflict, "the job is already " + std::string(api::toString(job.state)),
                           {{"state", std::string(api::toString(job.state))}});
        sendJson(res, 200, jobView(ctx, *ctx.jobs.job(job.id)).toJson());
    });
    router.add("DELETE", "/api/v1/jobs/{id}", Scope::kClient, [&ctx](const auto& req, auto& res) {
        const JobRecord job = findJob(ctx, req);
        ctx.jobs.remove(job.id);
        ctx.files.removeJob(job.id);
        res.status = 204;
    });
    router.add("GET", "/api/v1/jobs/{id}/preview.png", Scope::kClient,
               [&ctx](const auto& req, auto& res) { serveFile(ctx, req, res, FileStore::kPreview, "image/png"); });
    router.add("GET", "/api/v1/jobs/{id}/result.exr", Scope::kClient,
               [&ctx](const auto& req, auto& res) { serveFile(ctx, req, res, FileStore::kResultExr, "image/x-exr"); });
    router.add("GET", "/api/v1/jobs/{id}/result.png", Scope::kClient,
               [&ctx](const auto& req, auto& res) { serveFile(ctx, req, res, FileStore::kResultPng, "image/png"); });
}

}  // namespace pf::server
