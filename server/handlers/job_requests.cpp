#include "handlers/job_requests.h"

#include "api/device_memory.h"
#include "common/error.h"
#include "handlers/api_error.h"
#include "store/ids.h"

namespace pf::server {

RenderSettings readSettings(const nlohmann::json& settings, const std::string& pointerPrefix) {
    // RenderSettings::fromJson errors name a JSON pointer: a value outside its range is
    // 422, anything else (unknown key, wrong type) 400.
    try {
        return RenderSettings::fromJson(settings);
    } catch (const SettingsError& e) {
        const std::string message = e.what();
        const size_t slash = message.find(" /");
        const std::string pointer =
            slash == std::string::npos
                ? ""
                : pointerPrefix + message.substr(slash + 1, message.find(' ', slash + 1) - slash - 1);
        const bool range =
            message.find("must be in") != std::string::npos || message.find("out of range") != std::string::npos;
        throw ApiError(range ? 422 : 400, range ? ErrorCode::kOutOfRange : ErrorCode::kInvalidSettings, message,
                       {{"pointer", pointer}});
    }
}

void checkLimits(const ServerConfig& c, const RenderSettings& s) {
    auto refuse = [](const std::string& key, const std::string& limit) {
        throw ApiError(422, ErrorCode::kLimitExceeded, "/settings/" + key + " exceeds this server's limit of " + limit,
                       {{"pointer", "/settings/" + key}});
    };
    if (s.width > c.maxWidth) refuse("width", std::to_string(c.maxWidth));
    if (s.height > c.maxHeight) refuse("height", std::to_string(c.maxHeight));
    if (s.passes > c.maxPasses) refuse("passes", std::to_string(c.maxPasses));
    // "auto" is held to its ceiling: the most any of its passes emits.
    if (s.mostPhotonsPerPass() > c.maxPhotons) refuse("photons", std::to_string(c.maxPhotons));
    if (s.timeLimit > c.maxTimeLimit) refuse("timeLimit", std::to_string(c.maxTimeLimit));
}

void checkDeviceMemory(const ServerConfig& c, const SceneRecord& scene, const RenderSettings& s) {
    if (c.deviceMemoryBytes == 0) return;
    // Without the scene's materials the server cannot tell whether "auto" estimates a
    // map by SPPM (a point-lit scene with mirrors or glass): it assumes so where the
    // scene has lights, so that it never passes a job a worker must refuse.
    const bool photons = s.photons != 0 && scene.lights > 0;
    const bool sppm = photons && (s.estimator == Estimator::kSppm || s.estimator == Estimator::kAuto);
    const DeviceMemoryPlan plan =
        planDeviceMemory(sceneCountsFromTriangles(size_t(scene.triangles), 0, sppm, photons), s);
    try {
        pf::checkDeviceMemory(plan, c.deviceMemoryBytes, "this server's workers have (--device-memory-mb)");
    } catch (const SettingsError& e) {
        throw ApiError(422, ErrorCode::kLimitExceeded, e.what(), {{"pointer", "/settings"}});
    }
}

std::vector<std::pair<std::string, std::string>> labelFilters(const httplib::Request& req) {
    // Read from the raw query: cpp-httplib's parser keeps only the text after the last
    // '=' of a parameter, and ?label=k=v has two.
    std::vector<std::pair<std::string, std::string>> out;
    const size_t q = req.target.find('?');
    std::vector<std::string> texts;
    for (size_t at = q == std::string::npos ? req.target.size() : q + 1; at < req.target.size();) {
        size_t end = req.target.find('&', at);
        if (end == std::string::npos) end = req.target.size();
        const std::string param = req.target.substr(at, end - at);
        if (param.rfind("label=", 0) == 0) texts.push_back(httplib::detail::decode_url(param.substr(6), true));
        at = end + 1;
    }
    for (const std::string& text : texts) {
        const size_t eq = text.find('=');
        if (eq == std::string::npos || !api::isLabelKey(text.substr(0, eq)) || out.size() >= api::kMaxLabels)
            throw ApiError(400, ErrorCode::kInvalidParameter, "label must be key=value with a valid key",
                           {{"parameter", "label"}});
        out.emplace_back(text.substr(0, eq), text.substr(eq + 1));
    }
    return out;
}

Admission admit(Context& ctx, const httplib::Request& req, const api::CreateCommon& body) {
    Admission a{ctx.caller(req), {}, idempotencyKey(req), ctx.config.maxActiveJobsPerClient, ctx.config.maxQueuedJobs};
    std::optional<SceneRecord> scene = isSceneId(body.scene) ? ctx.catalog.scene(body.scene) : std::nullopt;
    if (scene && !(a.caller.admin || ctx.catalog.sceneOwnedBy(body.scene, a.caller.client)))
        scene.reset();  // not theirs
    if (!scene)
        throw ApiError(422, ErrorCode::kUnknownScene, "/scene names no uploaded scene", {{"pointer", "/scene"}});
    a.scene = *scene;
    // Keys are per client: another client's key never answers (or reveals) its job or batch.
    if (!a.idempotencyKey.empty()) a.idempotencyKey = a.caller.client + "\n" + a.idempotencyKey;
    return a;
}

void sendCreated(Context& ctx, httplib::Response& res, bool created, const std::string& self,
                 const nlohmann::json& view) {
    if (created) ctx.notifyQueue();
    else res.set_header("Idempotent-Replayed", "true");
    res.set_header("Location", self);
    sendJson(res, created ? 201 : 200, view);
}

std::string idempotencyKey(const httplib::Request& req) {
    std::string key = req.get_header_value("Idempotency-Key");
    if (key.size() > 200)
        throw ApiError(400, ErrorCode::kInvalidHeader, "Idempotency-Key may be at most 200 characters");
    return key;
}

void throwJobLimit(httplib::Response& res, const Caller& caller, const JobLimitError& e) {
    res.set_header("Retry-After", e.queueFull ? "10" : "30");
    if (e.queueFull)
        throw ApiError(503, ErrorCode::kQueueFull,
                       "the queue holds its maximum of " + std::to_string(e.limit) + " queued jobs; retry later",
                       {{"limit", e.limit}});
    throw ApiError(429, ErrorCode::kTooManyJobs,
                   "client " + caller.client + " already has " + std::to_string(e.limit) +
                       " queued or running jobs (the limit); wait for some to finish or cancel them",
                   {{"limit", e.limit}});
}

}  // namespace pf::server
