#include "handlers/job_requests.h"

#include "api/device_memory.h"
#include "common/error.h"
#include "handlers/api_error.h"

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
            slash == std::string::npos ? "" : pointerPrefix + message.substr(slash + 1, message.find(' ', slash + 1) - slash - 1);
        const bool range = message.find("must be in") != std::string::npos || message.find("out of range") != std::string::npos;
        throw ApiError(range ? 422 : 400, range ? ErrorCode::kOutOfRange : ErrorCode::kInvalidSettings, message, {{"pointer", pointer}});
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
    const bool sppm = photons && (s.estimator == "sppm" || s.estimator == "auto");
    const DeviceMemoryPlan plan = planDeviceMemory(sceneCountsFromTriangles(size_t(scene.triangles), 0, sppm, photons), s);
    try {
        pf::checkDeviceMemory(plan, c.deviceMemoryBytes, "this server's workers have (--device-memory-mb)");
    } catch (const SettingsError& e) {
        throw ApiError(422, ErrorCode::kLimitExceeded, e.what(), {{"pointer", "/settings"}});
    }
}

bool isLabelKey(const std::string& key) {
    if (key.empty() || key.size() > kMaxLabelKey) return false;
    for (char c : key)
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
              c == '/' || c == '-'))
            return false;
    return true;
}

nlohmann::json readLabels(const nlohmann::json& body) {
    auto it = body.find("labels");
    if (it == body.end() || it->is_null()) return nlohmann::json::object();
    if (!it->is_object()) throw ApiError(400, ErrorCode::kWrongType, "/labels must be an object of strings", {{"pointer", "/labels"}});
    if (it->size() > kMaxLabels)
        throw ApiError(422, ErrorCode::kTooManyLabels, "at most " + std::to_string(kMaxLabels) + " labels",
                       {{"pointer", "/labels"}, {"limit", kMaxLabels}});
    for (const auto& [key, value] : it->items()) {
        const std::string pointer = "/labels/" + key.substr(0, 80);
        if (!value.is_string()) throw ApiError(400, ErrorCode::kWrongType, pointer + " must be a string", {{"pointer", pointer}});
        if (!isLabelKey(key))
            throw ApiError(422, ErrorCode::kInvalidLabel, "label keys are 1 to 63 of A-Z a-z 0-9 . _ / -", {{"pointer", pointer}});
        if (value.get<std::string>().size() > kMaxLabelValue)
            throw ApiError(422, ErrorCode::kInvalidLabel, pointer + " is longer than " + std::to_string(kMaxLabelValue),
                           {{"pointer", pointer}});
    }
    return *it;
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
        if (eq == std::string::npos || !isLabelKey(text.substr(0, eq)) || out.size() >= kMaxLabels)
            throw ApiError(400, ErrorCode::kInvalidParameter, "label must be key=value with a valid key", {{"parameter", "label"}});
        out.emplace_back(text.substr(0, eq), text.substr(eq + 1));
    }
    return out;
}

std::string idempotencyKey(const httplib::Request& req) {
    std::string key = req.get_header_value("Idempotency-Key");
    if (key.size() > 200) throw ApiError(400, ErrorCode::kInvalidHeader, "Idempotency-Key may be at most 200 characters");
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
