// Interactive jobs (issue 15; api/openapi.yaml: CameraUpdate, InteractiveCamera, the
// frame and pick routes, PickRequest, PickResult, PickAnswer). The client moves the
// camera (PUT .../camera: stored in the job row, the older camera overwritten, so
// updates that come faster than a pass
// coalesce to the newest), long-polls the newest frame (GET .../frame?after=N) and asks
// what is under a pixel (POST .../pick, answered by the worker). The worker long-polls
// the camera (GET /leases/{id}/camera?after=V), posts a frame after every pass and
// answers picks. Only the camera moves: a request to change the scene or the settings
// is 422 scene_fixed. Another client's job is 404 like a missing one (findJob).
#include <chrono>
#include <cmath>

#include "api/tile_set.h"
#include "api/worker_protocol.h"
#include "handlers/api_error.h"
#include "handlers/job_requests.h"
#include "handlers/worker_scope.h"
#include "router.h"
#include "store/ids.h"

namespace pf::server {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kPickWaitMs = 5000;  // a double-click waits this long for the worker's answer

JobRecord interactiveJob(Context& ctx, const httplib::Request& req) {
    const std::string id = pathId(req, 1, isJobId, "job");
    auto job = ctx.jobs.job(id);
    if (!job || !ctx.caller(req).owns(job->owner))
        throw ApiError(404, ErrorCode::kNotFound, "no such job", {{"id", id}});
    if (!job->interactive)
        throw ApiError(409, ErrorCode::kConflict, "the job is not interactive (create it with \"interactive\": true)");
    return *job;
}

void requireLiveJob(const JobRecord& job) {
    if (job.terminal())
        throw ApiError(409, ErrorCode::kConflict, "the interactive job is " + std::string(api::toString(job.state)),
                       {{"state", std::string(api::toString(job.state))}});
}

// The lease's interactive job, checked live.
JobRecord leaseJob(Context& ctx, const httplib::Request& req, std::string* leaseId = nullptr) {
    const std::string id = heldLeaseId(ctx, req);
    std::string jobId;
    requireLive(ctx.jobs.check(id, &jobId));
    auto job = ctx.jobs.job(jobId);
    if (!job) requireLive(LeaseStatus::kUnknown);
    if (!job->interactive) throw ApiError(409, ErrorCode::kConflict, "the lease's job is not interactive");
    if (leaseId) *leaseId = id;
    return *job;
}

Clock::time_point deadlineAfter(const httplib::Request& req, Context& ctx, int fallbackSeconds) {
    const int wait = queryInt(req, "wait", fallbackSeconds, 0, ctx.config.maxLongPollSeconds);
    return Clock::now() + std::chrono::seconds(wait);
}

// PUT /jobs/{id}/camera: CameraUpdate → InteractiveCamera (its version).
void putCamera(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const JobRecord job = interactiveJob(ctx, req);
    const nlohmann::json body = parseJsonObject(req);
    for (const char* fixed : {"scene", "settings", "width", "height", "time", "animation", "camera"})
        if (body.contains(fixed))
            throw ApiError(422, ErrorCode::kSceneFixed,
                           std::string("an interactive job's scene and settings are fixed; only cameraTransform and "
                                       "yfov move (open another interactive job for another scene): /") + fixed,
                           {{"pointer", std::string("/") + fixed}});
    rejectUnknownFields(body, {"cameraTransform", "yfov"});
    // The pose is validated as the settings validate one (rigid, uniform scale, finite).
    nlohmann::json probe = job.settings;
    if (body.contains("cameraTransform")) probe["cameraTransform"] = body["cameraTransform"];
    readSettings(probe, "");
    nlohmann::json camera = {{"cameraTransform", body.value("cameraTransform", nlohmann::json())},
                             {"yfov", nullptr}};
    if (body.contains("yfov") && !body["yfov"].is_null()) {
        if (!body["yfov"].is_number()) throw ApiError(400, ErrorCode::kWrongType, "/yfov must be a number (radians)");
        const double yfov = body["yfov"].get<double>();
        if (!(yfov > 0.001 && yfov < 3.1))
            throw ApiError(422, ErrorCode::kOutOfRange, "/yfov must be in (0.001, 3.1) radians",
                           {{"pointer", "/yfov"}});
        camera["yfov"] = yfov;
    }
    requireLiveJob(job);
    const std::optional<int> version = ctx.jobs.setCamera(job.id, camera);
    if (!version) throw ApiError(409, ErrorCode::kConflict, "the interactive job ended");
    ctx.interactive.touch(job.id, ctx.clock.nowMs(), true);
    ctx.interactive.cameraChanged(job.id);
    camera["version"] = *version;
    camera["picks"] = nlohmann::json::array();
    sendJson(res, 200, camera);
}

// GET /jobs/{id}/frame?after=N&wait=S: the newest frame after N, or 204.
void getFrame(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const JobRecord job = interactiveJob(ctx, req);
    requireLiveJob(job);
    const int64_t after =
        req.has_param("after") ? std::max<int64_t>(0, std::atoll(req.get_param_value("after").c_str())) : 0;
    ctx.interactive.touch(job.id, ctx.clock.nowMs(), false);
    auto frame = ctx.interactive.waitFrame(job.id, uint64_t(after), deadlineAfter(req, ctx, 10), ctx.stopping);
    ctx.interactive.touch(job.id, ctx.clock.nowMs(), false);
    res.set_header("Cache-Control", "no-store");
    if (!frame) {
        res.status = 204;
        return;
    }
    res.set_content(frame->tileSet, "application/octet-stream");
}

// POST /jobs/{id}/pick {x, y} → {hit: [x, y, z] | null}, from the worker.
void pick(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const JobRecord job = interactiveJob(ctx, req);
    requireLiveJob(job);
    const nlohmann::json body = parseJsonObject(req);
    rejectUnknownFields(body, {"x", "y"});
    for (const char* k : {"x", "y"})
        if (!body.contains(k) || !body[k].is_number())
            throw ApiError(400, ErrorCode::kMissingField, std::string("/") + k + " (a pixel coordinate) is required",
                           {{"pointer", std::string("/") + k}});
    ctx.interactive.touch(job.id, ctx.clock.nowMs(), true);
    const uint64_t id = ctx.interactive.addPick(job.id, body["x"].get<double>(), body["y"].get<double>());
    auto hit =
        ctx.interactive.waitPick(job.id, id, Clock::now() + std::chrono::milliseconds(kPickWaitMs), ctx.stopping);
    if (!hit) {
        res.set_header("Retry-After", "1");
        throw ApiError(503, ErrorCode::kNotReady, "no worker answered the pick in time (is the job leased?)");
    }
    sendJson(res, 200, {{"hit", *hit ? nlohmann::json(**hit) : nlohmann::json()}});
}

// GET /leases/{id}/camera?after=V&wait=S: the newest camera when newer than V or a pick
// waits, else 204 at the deadline.
void workerCamera(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    JobRecord job = leaseJob(ctx, req);
    const int after = queryInt(req, "after", 0, 0, 1 << 30);
    ctx.interactive.watch(job.id, ctx.clock.nowMs());
    const auto deadline = deadlineAfter(req, ctx, 0);
    while (true) {
        const uint64_t seen = ctx.interactive.changes(job.id);
        const auto picks = ctx.interactive.pendingPicks(job.id);
        if (job.cameraVersion > after || !picks.empty()) {
            nlohmann::json out =
                job.camera.is_object() ? job.camera : nlohmann::json{{"cameraTransform", nullptr}, {"yfov", nullptr}};
            out["version"] = job.cameraVersion;
            out["picks"] = nlohmann::json::array();
            for (const auto& p : picks) out["picks"].push_back({{"id", p.id}, {"x", p.x}, {"y", p.y}});
            sendJson(res, 200, out);
            return;
        }
        if (Clock::now() >= deadline || ctx.stopping) break;
        ctx.interactive.waitChange(job.id, seen, deadline, ctx.stopping);
        job = leaseJob(ctx, req);
    }
    res.status = 204;
}

// POST /leases/{id}/frame: every tile of the image after a pass, view = camera version.
void postFrame(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const JobRecord job = leaseJob(ctx, req);
    api::TileSetHeader header;
    const api::TileCheck check = api::checkTileSet(req.body, uint32_t(std::max(0, job.settings.value("width", 0))),
                                                   uint32_t(std::max(0, job.settings.value("height", 0))),
                                                   uint32_t(std::max(0, job.passesTotal)), &header, nullptr, true);
    if (!check) throw ApiError(check.status, check.code, check.message);
    if (int64_t(header.view) > job.cameraVersion)
        throw ApiError(422, ErrorCode::kInvalidTiles, "the frame's view is newer than the job's camera",
                       {{"view", header.view}, {"camera", job.cameraVersion}});
    ctx.uploadBytes += req.body.size();
    ctx.interactive.putFrame(job.id, req.body);
    res.status = 204;
}

// POST /leases/{id}/pick {id, hit}: the worker's answer to a pick.
void answerPick(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const JobRecord job = leaseJob(ctx, req);
    const nlohmann::json body = parseJsonObject(req);
    rejectUnknownFields(body, {"id", "hit"});
    if (!body.contains("id") || !body["id"].is_number_unsigned())
        throw ApiError(400, ErrorCode::kMissingField, "/id (the pick's) is required", {{"pointer", "/id"}});
    InteractiveHub::Hit hit;
    if (body.contains("hit") && !body["hit"].is_null()) {
        const auto& h = body["hit"];
        if (!h.is_array() || h.size() != 3 || !h[0].is_number() || !h[1].is_number() || !h[2].is_number())
            throw ApiError(400, ErrorCode::kWrongType, "/hit must be 3 numbers or null", {{"pointer", "/hit"}});
        hit = std::array<double, 3>{h[0].get<double>(), h[1].get<double>(), h[2].get<double>()};
    }
    if (!ctx.interactive.answerPick(job.id, body["id"].get<uint64_t>(), hit))
        throw ApiError(404, ErrorCode::kNotFound, "no such pick waits (answered, or its client gave up)");
    res.status = 204;
}

// PUT /leases/{id}/view: InteractiveView, where the worker's camera starts.
void putView(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const JobRecord job = leaseJob(ctx, req);
    const nlohmann::json body = parseJsonObject(req);
    rejectUnknownFields(body, {"cameraTransform", "yfov", "boundsMin", "boundsMax"});
    auto numbers = [&](const char* key, size_t n) {
        const auto it = body.find(key);
        if (it == body.end() || !it->is_array() || it->size() != n)
            throw ApiError(400, ErrorCode::kWrongType,
                           std::string("/") + key + " must be " + std::to_string(n) + " numbers");
        for (const auto& v : *it)
            if (!v.is_number() || !std::isfinite(v.get<double>()))
                throw ApiError(400, ErrorCode::kWrongType, std::string("/") + key + " must be finite numbers");
    };
    numbers("cameraTransform", 16);
    numbers("boundsMin", 3);
    numbers("boundsMax", 3);
    if (!body.contains("yfov") || !body["yfov"].is_number())
        throw ApiError(400, ErrorCode::kWrongType, "/yfov must be a number");
    ctx.interactive.setView(job.id, body);
    res.status = 204;
}

}  // namespace

void registerInteractiveRoutes(Router& router) {
    Context& ctx = router.context();
    auto bind = [&ctx](void (*f)(Context&, const httplib::Request&, httplib::Response&)) {
        return [&ctx, f](const httplib::Request& req, httplib::Response& res) { f(ctx, req, res); };
    };
    router.add("PUT", "/api/v1/jobs/{id}/camera", Scope::kClient, bind(putCamera));
    router.add("GET", "/api/v1/jobs/{id}/frame", Scope::kClient, bind(getFrame));
    router.add("POST", "/api/v1/jobs/{id}/pick", Scope::kClient, bind(pick));
    router.add("GET", "/api/v1/leases/{id}/camera", Scope::kWorker, bind(workerCamera));
    router.add("POST", "/api/v1/leases/{id}/frame", Scope::kWorker, bind(postFrame));
    router.add("POST", "/api/v1/leases/{id}/pick", Scope::kWorker, bind(answerPick));
    router.add("PUT", "/api/v1/leases/{id}/view", Scope::kWorker, bind(putView));
}

}  // namespace pf::server
