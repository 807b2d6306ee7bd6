// Jobs (api/openapi.yaml: JobCreate, Job, JobList): create with an Idempotency-Key and
// labels, list filtered by state, batch and labels with pagination, read, cancel, delete, and download the
// latest preview and the result.
#include <cmath>

#include "common/error.h"
#include "handlers/api_error.h"
#include "handlers/job_requests.h"
#include "handlers/job_json.h"
#include "api/render_settings.h"
#include "router.h"
#include "store/ids.h"

namespace pf::server {
namespace {

void createJob(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json body = parseJsonObject(req);
    rejectUnknownFields(body, {"scene", "settings", "priority", "name", "labels", "interactive"});
    const std::string sceneId = stringField(body, "scene", "", 64);
    if (sceneId.empty()) throw ApiError(400, ErrorCode::kMissingField, "/scene is required", {{"pointer", "/scene"}});
    const Caller caller = ctx.caller(req);
    if (!isSceneId(sceneId) || !ctx.catalog.scene(sceneId) || !(caller.admin || ctx.catalog.sceneOwnedBy(sceneId, caller.client)))
        throw ApiError(422, ErrorCode::kUnknownScene, "/scene names no uploaded scene", {{"pointer", "/scene"}});
    const nlohmann::json settingsJson = body.contains("settings") ? body["settings"] : nlohmann::json::object();
    const RenderSettings settings = readSettings(settingsJson);
    checkLimits(ctx.config, settings);
    checkDeviceMemory(ctx.config, *ctx.catalog.scene(sceneId), settings);

    NewJob job;
    job.sceneId = sceneId;
    job.name = stringField(body, "name", "", 200);
    job.priority = intField(body, "priority", 0, -100, 100);
    job.settings = settings.toJson();
    job.passesTotal = settings.passes;
    job.labels = readLabels(body);
    if (body.contains("interactive")) {
        if (!body["interactive"].is_boolean())
            throw ApiError(400, ErrorCode::kWrongType, "/interactive must be a boolean", {{"pointer", "/interactive"}});
        job.interactive = body["interactive"].get<bool>();
    }
    // Keys are per client: another client's key never answers (or reveals) its job.
    job.idempotencyKey = idempotencyKey(req);
    if (!job.idempotencyKey.empty()) job.idempotencyKey = caller.client + "\n" + job.idempotencyKey;
    job.owner = caller.client;
    job.maxActiveForOwner = ctx.config.maxActiveJobsPerClient;
    job.maxQueued = ctx.config.maxQueuedJobs;
    std::pair<JobRecord, bool> made;
    try {
        made = ctx.jobs.create(job);
    } catch (const JobLimitError& e) {
        throwJobLimit(res, caller, e);
    }
    auto& [record, created] = made;
    if (created && record.interactive) ctx.interactive.touch(record.id, ctx.clock.nowMs(), true);
    if (created) ctx.notifyQueue();
    else res.set_header("Idempotent-Replayed", "true");
    res.set_header("Location", "/api/v1/jobs/" + record.id);
    sendJson(res, created ? 201 : 200, jobJson(ctx, record));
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
    for (size_t i = 0; i < jobs.size() && int(i) < limit; ++i) out["jobs"].push_back(jobJson(ctx, jobs[i]));
    if (int(jobs.size()) > limit) out["nextOffset"] = offset + limit;
    sendJson(res, 200, out);
}

JobRecord findJob(Context& ctx, const httplib::Request& req) {
    const std::string id = pathId(req, 1, isJobId, "job");
    auto job = ctx.jobs.job(id);
    // Another client's job is answered exactly like a missing one: existence does not leak.
    if (!job || !ctx.caller(req).owns(job->owner)) throw ApiError(404, ErrorCode::kNotFound, "no such job", {{"id", id}});
    return *job;
}

void serveFile(Context& ctx, const httplib::Request& req, httplib::Response& res, std::string_view name,
               const char* contentType) {
    const JobRecord job = findJob(ctx, req);
    // A result is the job's once the store recorded it (the job is done): files written
    // for an upload the store then refused (a full disk) stay invisible.
    const bool result = name == FileStore::kResultExr || name == FileStore::kResultPng;
    auto bytes = result && !job.hasResult ? std::nullopt : ctx.files.read(ctx.files.jobFile(job.id, name));
    if (!bytes) throw ApiError(404, ErrorCode::kNotReady, std::string(name) + " is not available yet", {{"state", std::string(api::toString(job.state))}});
    res.set_content(*bytes, contentType);
}

}  // namespace

void registerJobRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("POST", "/api/v1/jobs", Scope::kClient, [&ctx](const auto& req, auto& res) { createJob(ctx, req, res); });
    router.add("GET", "/api/v1/jobs", Scope::kClient, [&ctx](const auto& req, auto& res) { listJobs(ctx, req, res); });
    router.add("GET", "/api/v1/jobs/{id}", Scope::kClient,
               [&ctx](const auto& req, auto& res) { sendJson(res, 200, jobJson(ctx, findJob(ctx, req))); });
    router.add("POST", "/api/v1/jobs/{id}/cancel", Scope::kClient, [&ctx](const auto& req, auto& res) {
        const JobRecord job = findJob(ctx, req);
        if (ctx.jobs.cancel(job.id) == JobStateMachine::CancelResult::kAlreadyFinal)
            throw ApiError(409, ErrorCode::kConflict, "the job is already " + std::string(api::toString(job.state)),
                           {{"state", std::string(api::toString(job.state))}});
        sendJson(res, 200, jobJson(ctx, *ctx.jobs.job(job.id)));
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
