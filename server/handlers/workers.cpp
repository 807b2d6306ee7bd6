// Workers and leases (api/openapi.yaml: WorkerRegistration, Worker, LeaseRequest,
// Lease, Heartbeat, HeartbeatReply, CheckpointStored, ResultUpload, LeaseFailure):
// workers pull. A lease request long-polls and answers 200 with a lease or 204;
// heartbeats carry progress and answer
// {"cancel": true} once the job is cancelled; an expired lease is 410 and one that
// moved on (done, failed, replaced) is 409. Uploads (preview, checkpoint, result) are
// accepted only on a live lease. A worker token reaches only its group's workers and
// leases (handlers/worker_scope.h): another group's lease is 404 like a missing one.
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "api/checkpoint.h"
#include "api/paths.h"
#include "api/worker_protocol.h"
#include "handlers/api_error.h"
#include "handlers/worker_scope.h"
#include "router.h"
#include "store/ids.h"

namespace pf::server {
namespace {

int64_t steadyMs() {
    using namespace std::chrono;
    return duration_cast<milliseconds>(steady_clock::now().time_since_epoch()).count();
}

// After writing a job's file: when the job was deleted meanwhile (between the check and
// the write), the file just written is removed too, so a deleted job leaves nothing.
void requireLiveAfterWrite(Context& ctx, const std::string& jobId, LeaseStatus status) {
    if (status == LeaseStatus::kUnknown && !ctx.jobs.job(jobId)) ctx.files.removeJob(jobId);
    requireLive(status);
}

void registerWorker(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json body = parseJsonObject(req);
    rejectUnknownFields(body, {"name", "eglDevice", "glRenderer", "software"});
    WorkerRecord w;
    w.name = stringField(body, "name", "", 200);
    const Caller caller = ctx.caller(req);
    w.group = caller.everyGroup ? "default" : caller.workerGroup;
    if (w.name.empty()) throw ApiError(400, ErrorCode::kMissingField, "/name is required", {{"pointer", "/name"}});
    w.eglDevice = stringField(body, "eglDevice", "", 500);
    w.glRenderer = stringField(body, "glRenderer", "", 500);
    if (body.contains("software")) {
        if (!body["software"].is_boolean()) throw ApiError(400, ErrorCode::kWrongType, "/software must be a boolean");
        w.software = body["software"].get<bool>();
    }
    w = ctx.catalog.addWorker(w);
    ctx.farm.sawWorker(w.id, ctx.clock.nowMs());
    sendJson(res, 201, api::WorkerInfo{w.id, w.name, w.eglDevice, w.glRenderer, w.software}.toJson());
}

nlohmann::json workerJson(Context& ctx, const WorkerRecord& w) {
    const bool quarantined = w.quarantinedUntilMs && *w.quarantinedUntilMs > ctx.clock.nowMs();
    return {{"id", w.id},
            {"name", w.name},
            {"eglDevice", w.eglDevice},
            {"glRenderer", w.glRenderer},
            {"software", w.software},
            {"registeredAt", w.registeredMs},
            {"lastSeenAt", w.lastSeenMs},
            {"failures", w.failures},
            {"consecutiveFailures", w.consecutiveFailures},
            {"state", quarantined ? "quarantined" : "active"},
            {"quarantinedUntil", quarantined ? nlohmann::json(*w.quarantinedUntilMs) : nlohmann::json()},
            {"group", w.group}};
}

// A quarantined worker is told so, and until when, instead of being handed a lease.
void refuseIfQuarantined(Context& ctx, const std::string& workerId, httplib::Response& res) {
    if (auto until = ctx.jobs.quarantinedUntil(workerId)) {
        res.set_header("Retry-After", std::to_string(std::max<int64_t>(1, (*until - ctx.clock.nowMs() + 999) / 1000)));
        throw ApiError(403, ErrorCode::kWorkerQuarantined,
                       "this worker failed " + std::to_string(ctx.config.workerFailureLimit) +
                           " leases in a row and is out of rotation until its cool-down ends or a client enables it",
                       {{"until", *until}, {"worker", workerId}});
    }
}

api::Lease leaseFor(Context& ctx, const LeaseRecord& lease, const JobRecord& job) {
    auto scene = ctx.catalog.scene(job.sceneId);
    api::Lease out;
    out.id = lease.id;
    out.expiresAt = lease.expiresMs;
    out.ttlSeconds = double(ctx.config.leaseMs) / 1000.0;
    out.job = {job.id, job.settings, job.passesTotal};
    out.scene = {job.sceneId, scene ? scene->format : "", api::paths::sceneFile(job.sceneId)};
    if (lease.startPass > 0)
        out.checkpoint = api::Lease::Checkpoint{api::paths::lease(lease.id, "checkpoint"), lease.startPass};
    if (job.interactive) {
        // The newest camera: a worker taking over a dead one's lease starts from it.
        nlohmann::json camera =
            job.camera.is_object() ? job.camera : nlohmann::json{{"cameraTransform", nullptr}, {"yfov", nullptr}};
        camera["version"] = job.cameraVersion;
        camera["picks"] = nlohmann::json::array();
        out.interactive = api::InteractiveCamera::fromJson(camera);
    }
    return out;
}

void requestLease(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json body = parseJsonObject(req);
    rejectUnknownFields(body, {"worker", "waitSeconds"});
    const std::string workerId = stringField(body, "worker", "", 64);
    const Caller caller = ctx.caller(req);
    if (!isWorkerId(workerId) || !groupWorker(ctx, caller, workerId))
        throw ApiError(422, ErrorCode::kUnknownWorker, "/worker names no registered worker; register first",
                       {{"pointer", "/worker"}});
    const int wait = intField(body, "waitSeconds", 0, 0, ctx.config.maxLongPollSeconds);
    refuseIfQuarantined(ctx, workerId, res);
    const int64_t deadline = steadyMs() + int64_t(wait) * 1000;
    while (true) {
        ctx.farm.sawWorker(workerId, ctx.clock.nowMs());  // a long-polling worker is alive
        if (auto lease = ctx.jobs.leaseNext(workerId)) {
            // The group was revoked while this request waited: its revocation may have
            // run before this lease was made, so requeue again.
            if (!caller.everyGroup && !ctx.caller(req).worker) {
                ctx.jobs.revokeWorkerGroup(caller.workerGroup, {});
                throw ApiError(401, ErrorCode::kUnauthorized, "the worker token was revoked");
            }
            sendJson(res, 200, leaseFor(ctx, lease->first, lease->second).toJson());
            return;
        }
        const int64_t left = deadline - steadyMs();
        if (left <= 0 || ctx.stopping) break;
        std::unique_lock lock(ctx.queueMutex);
        ctx.queueChanged.wait_for(lock, std::chrono::milliseconds(std::min<int64_t>(left, 250)));
    }
    res.status = 204;
}

std::optional<double> optionalNumber(const nlohmann::json& body, const char* key) {
    auto it = body.find(key);
    if (it == body.end() || it->is_null()) return std::nullopt;
    if (!it->is_number())
        throw ApiError(400, ErrorCode::kWrongType, std::string("/") + key + " must be a number or null");
    return it->get<double>();
}

// The heartbeat's report of the worker's last pass, for /metrics: both optional,
// finite and not negative.
struct PassReport {
    std::optional<double> passSeconds, photonsPerSecond;
};

PassReport passReport(const nlohmann::json& body) {
    PassReport r{optionalNumber(body, "passSeconds"), optionalNumber(body, "photonsPerSecond")};
    for (auto [value, key] :
         {std::pair{r.passSeconds, "passSeconds"}, std::pair{r.photonsPerSecond, "photonsPerSecond"}})
        if (value && !(std::isfinite(*value) && *value >= 0))
            throw ApiError(422, ErrorCode::kOutOfRange, std::string("/") + key + " must be a finite number >= 0",
                           {{"pointer", std::string("/") + key}});
    return r;
}

void recordPassReport(Context& ctx, const std::optional<LeaseRecord>& lease, const PassReport& report) {
    if (!lease) return;
    const int64_t now = ctx.clock.nowMs();
    if (report.passSeconds) ctx.farm.recordPass(lease->workerId, *report.passSeconds, report.photonsPerSecond, now);
    else ctx.farm.sawWorker(lease->workerId, now);
}

void heartbeat(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = heldLeaseId(ctx, req);
    const nlohmann::json body = parseJsonObject(req);
    rejectUnknownFields(body, {"passes", "errorEstimate", "passSeconds", "photonsPerSecond"});
    const PassReport report = passReport(body);
    auto lease = ctx.jobs.lease(id);
    auto job = lease ? ctx.jobs.job(lease->jobId) : std::nullopt;
    // A deleted job (or an unknown lease) is 404 before the body is judged against the
    // job, so the worker stops at its next heartbeat.
    if (!job) requireLive(LeaseStatus::kUnknown);
    const int total = job->passesTotal;
    const int passes = intField(body, "passes", 0, 0, std::max(total, 0));
    const LeaseStatus status = ctx.jobs.heartbeat(id, passes, optionalNumber(body, "errorEstimate"));
    if (status == LeaseStatus::kCancelled) {
        sendJson(res, 200, api::HeartbeatReply{true, std::nullopt}.toJson());
        return;
    }
    if (status == LeaseStatus::kExpired) ctx.notifyQueue();
    requireLive(status);
    recordPassReport(ctx, lease, report);
    sendJson(res, 200, api::HeartbeatReply{false, ctx.jobs.lease(id)->expiresMs}.toJson());
}

void putPreview(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = heldLeaseId(ctx, req);
    if (req.body.size() < 8 || std::memcmp(req.body.data(), "\x89PNG\r\n\x1a\n", 8) != 0)
        throw ApiError(400, ErrorCode::kInvalidPng, "the preview must be a PNG file");
    requireLive(ctx.jobs.check(id));
    ctx.previewRate.admit(id, ctx.config.previewMinIntervalMs, res);
    std::string jobId;
    requireLive(ctx.jobs.check(id, &jobId));
    ctx.uploadBytes += req.body.size();
    ctx.files.writeAtomic(ctx.files.jobFile(jobId, FileStore::kPreview), req.body);
    requireLiveAfterWrite(ctx, jobId, ctx.jobs.recordPreview(id));
    res.status = 204;
}

void putCheckpoint(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = heldLeaseId(ctx, req);
    std::string jobId;
    requireLive(ctx.jobs.check(id, &jobId));
    const JobRecord job = *ctx.jobs.job(jobId);
    if (job.interactive) throw ApiError(409, ErrorCode::kConflict, "interactive jobs are not checkpointed");
    api::CheckpointHeader header;
    const std::string problem = api::checkCheckpoint(req.body, job.settings.value("width", 0),
                                                job.settings.value("height", 0), job.passesTotal, &header);
    if (!problem.empty()) throw ApiError(422, ErrorCode::kInvalidCheckpoint, problem);
    ctx.uploadBytes += req.body.size();
    ctx.files.writeAtomic(ctx.files.jobFile(jobId, FileStore::kCheckpoint), req.body);
    requireLiveAfterWrite(ctx, jobId, ctx.jobs.recordCheckpoint(id, int(header.passes)));
    sendJson(res, 200, {{"passes", header.passes}});
}

void getCheckpoint(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = heldLeaseId(ctx, req);
    std::string jobId;
    requireLive(ctx.jobs.check(id, &jobId));
    auto bytes = ctx.files.read(ctx.files.jobFile(jobId, FileStore::kCheckpoint));
    if (!bytes) throw ApiError(404, ErrorCode::kNotFound, "the job has no checkpoint");
    res.set_content(*bytes, "application/octet-stream");
}

void putResult(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = heldLeaseId(ctx, req);
    std::string jobId;
    requireLive(ctx.jobs.check(id, &jobId));
    if (!req.has_file("exr") || !req.has_file("png"))
        throw ApiError(400, ErrorCode::kMissingPart, "the result is multipart/form-data with parts exr and png");
    const std::string exr = req.get_file_value("exr").content, png = req.get_file_value("png").content;
    if (exr.size() < 4 || std::memcmp(exr.data(), "\x76\x2f\x31\x01", 4) != 0)
        throw ApiError(400, ErrorCode::kInvalidExr, "part exr is not an OpenEXR file");
    if (png.size() < 8 || std::memcmp(png.data(), "\x89PNG\r\n\x1a\n", 8) != 0)
        throw ApiError(400, ErrorCode::kInvalidPng, "part png is not a PNG file");
    const JobRecord job = *ctx.jobs.job(jobId);
    int passes = job.passesDone;
    std::optional<double> errorEstimate = job.errorEstimate;
    if (req.has_file("summary")) {
        nlohmann::json summary = nlohmann::json::parse(req.get_file_value("summary").content, nullptr, false);
        if (!summary.is_object()) throw ApiError(400, ErrorCode::kInvalidJson, "part summary is not a JSON object");
        passes = intField(summary, "passes", passes, 0, job.passesTotal);
        errorEstimate = optionalNumber(summary, "errorEstimate");
    }
    ctx.uploadBytes += exr.size() + png.size();
    ctx.files.writeAtomic(ctx.files.jobFile(jobId, FileStore::kResultExr), exr);
    ctx.files.writeAtomic(ctx.files.jobFile(jobId, FileStore::kResultPng), png);
    requireLiveAfterWrite(ctx, jobId, ctx.jobs.complete(id, passes, errorEstimate));
    ctx.previewRate.forget(id);
    res.status = 204;
}

void failLease(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = heldLeaseId(ctx, req);
    const nlohmann::json body = parseJsonObject(req);
    rejectUnknownFields(body, {"message"});
    const std::string message = stringField(body, "message", "the worker reported a failure", 2000);
    requireLive(ctx.jobs.fail(id, message));
    ctx.notifyQueue();
    res.status = 204;
}

}  // namespace

void registerWorkerRoutes(Router& router) {
    Context& ctx = router.context();
    auto bind = [&ctx](void (*f)(Context&, const httplib::Request&, httplib::Response&)) {
        return [&ctx, f](const httplib::Request& req, httplib::Response& res) { f(ctx, req, res); };
    };
    router.add("POST", "/api/v1/workers", Scope::kWorker, bind(registerWorker));
    router.add("GET", "/api/v1/workers", Scope::kClient, [&ctx](const auto&, auto& res) {
        nlohmann::json out = {{"workers", nlohmann::json::array()}};
        for (const auto& w : ctx.catalog.workers()) out["workers"].push_back(workerJson(ctx, w));
        sendJson(res, 200, out);
    });
    router.add("POST", "/api/v1/workers/{id}/enable", Scope::kClient, [&ctx](const auto& req, auto& res) {
        const std::string id = pathId(req, 1, isWorkerId, "worker");
        if (!ctx.jobs.enableWorker(id)) throw ApiError(404, ErrorCode::kNotFound, "no such worker", {{"id", id}});
        ctx.notifyQueue();
        sendJson(res, 200, workerJson(ctx, *ctx.catalog.worker(id)));
    });
    router.add("POST", "/api/v1/leases", Scope::kWorker, bind(requestLease));
    router.add("POST", "/api/v1/leases/{id}/heartbeat", Scope::kWorker, bind(heartbeat));
    router.add("PUT", "/api/v1/leases/{id}/preview", Scope::kWorker, bind(putPreview));
    router.add("PUT", "/api/v1/leases/{id}/checkpoint", Scope::kWorker, bind(putCheckpoint));
    router.add("GET", "/api/v1/leases/{id}/checkpoint", Scope::kWorker, bind(getCheckpoint));
    router.add("PUT", "/api/v1/leases/{id}/result", Scope::kWorker, bind(putResult));
    router.add("POST", "/api/v1/leases/{id}/fail", Scope::kWorker, bind(failLease));
}

}  // namespace pf::server
