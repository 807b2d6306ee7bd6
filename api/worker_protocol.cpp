#include "api/worker_protocol.h"

namespace pf::api {
namespace {

// Strict field access for fromJson: present and of the right type, else WireError.
const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& at) {
    if (!j.is_object()) throw WireError("api: " + (at.empty() ? std::string("/") : at) + " must be an object");
    auto it = j.find(key);
    if (it == j.end()) throw WireError("api: " + at + "/" + key + " is missing");
    return *it;
}

std::string text(const nlohmann::json& j, const char* key, const std::string& at) {
    const nlohmann::json& v = field(j, key, at);
    if (!v.is_string()) throw WireError("api: " + at + "/" + key + " must be a string");
    return v.get<std::string>();
}

int64_t integer(const nlohmann::json& j, const char* key, const std::string& at) {
    const nlohmann::json& v = field(j, key, at);
    if (!v.is_number_integer()) throw WireError("api: " + at + "/" + key + " must be an integer");
    return v.get<int64_t>();
}

double number(const nlohmann::json& j, const char* key, const std::string& at) {
    const nlohmann::json& v = field(j, key, at);
    if (!v.is_number()) throw WireError("api: " + at + "/" + key + " must be a number");
    return v.get<double>();
}

bool boolean(const nlohmann::json& j, const char* key, const std::string& at) {
    const nlohmann::json& v = field(j, key, at);
    if (!v.is_boolean()) throw WireError("api: " + at + "/" + key + " must be a boolean");
    return v.get<bool>();
}

nlohmann::json optionalNumber(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

}  // namespace

nlohmann::json WorkerRegistration::toJson() const {
    return {{"name", name}, {"eglDevice", eglDevice}, {"glRenderer", glRenderer}, {"software", software}};
}

nlohmann::json WorkerInfo::toJson() const {
    return {{"id", id}, {"name", name}, {"eglDevice", eglDevice}, {"glRenderer", glRenderer}, {"software", software}};
}

WorkerInfo WorkerInfo::fromJson(const nlohmann::json& j) {
    WorkerInfo w;
    w.id = text(j, "id", "");
    w.name = text(j, "name", "");
    if (j.contains("eglDevice")) w.eglDevice = text(j, "eglDevice", "");
    if (j.contains("glRenderer")) w.glRenderer = text(j, "glRenderer", "");
    if (j.contains("software")) w.software = boolean(j, "software", "");
    return w;
}

nlohmann::json LeaseRequest::toJson() const { return {{"worker", worker}, {"waitSeconds", waitSeconds}}; }

nlohmann::json Lease::toJson() const {
    nlohmann::json out = {
        {"id", id},
        {"expiresAt", expiresAt},
        {"ttlSeconds", ttlSeconds},
        {"job", {{"id", job.id}, {"settings", job.settings}, {"passesTotal", job.passesTotal}}},
        {"scene", {{"id", scene.id}, {"format", scene.format}, {"url", scene.url}}},
        {"checkpoint", nullptr},
    };
    if (checkpoint) out["checkpoint"] = {{"url", checkpoint->url}, {"passes", checkpoint->passes}};
    if (interactive) out["interactive"] = interactive->toJson();
    return out;
}

Lease Lease::fromJson(const nlohmann::json& j) {
    Lease l;
    l.id = text(j, "id", "");
    l.expiresAt = integer(j, "expiresAt", "");
    l.ttlSeconds = number(j, "ttlSeconds", "");
    if (!(l.ttlSeconds > 0)) throw WireError("api: /ttlSeconds must be positive");
    const nlohmann::json& job = field(j, "job", "");
    l.job.id = text(job, "id", "/job");
    l.job.settings = field(job, "settings", "/job");
    l.job.passesTotal = int(integer(job, "passesTotal", "/job"));
    const nlohmann::json& scene = field(j, "scene", "");
    l.scene.id = text(scene, "id", "/scene");
    l.scene.format = text(scene, "format", "/scene");
    l.scene.url = text(scene, "url", "/scene");
    const nlohmann::json& checkpoint = field(j, "checkpoint", "");
    if (!checkpoint.is_null())
        l.checkpoint = Checkpoint{text(checkpoint, "url", "/checkpoint"),
                                  int(integer(checkpoint, "passes", "/checkpoint"))};
    if (j.contains("interactive")) l.interactive = InteractiveCamera::fromJson(j["interactive"]);
    return l;
}

nlohmann::json InteractiveCamera::toJson() const {
    nlohmann::json out = {{"version", version}, {"cameraTransform", nullptr}, {"yfov", nullptr},
                          {"picks", nlohmann::json::array()}};
    if (cameraTransform) out["cameraTransform"] = *cameraTransform;
    if (yfov) out["yfov"] = *yfov;
    for (const Pick& p : picks) out["picks"].push_back({{"id", p.id}, {"x", p.x}, {"y", p.y}});
    return out;
}

InteractiveCamera InteractiveCamera::fromJson(const nlohmann::json& j) {
    if (!j.is_object()) throw WireError("api: /interactive must be an object");
    InteractiveCamera c;
    c.version = int(integer(j, "version", "/interactive"));
    const nlohmann::json& t = field(j, "cameraTransform", "/interactive");
    if (!t.is_null()) {
        if (!t.is_array() || t.size() != 16) throw WireError("api: /interactive/cameraTransform must be 16 numbers");
        std::array<double, 16> m{};
        for (size_t i = 0; i < 16; ++i) {
            if (!t[i].is_number()) throw WireError("api: /interactive/cameraTransform must be 16 numbers");
            m[i] = t[i].get<double>();
        }
        c.cameraTransform = m;
    }
    const nlohmann::json& yfov = field(j, "yfov", "/interactive");
    if (!yfov.is_null()) c.yfov = number(j, "yfov", "/interactive");
    for (const auto& p : field(j, "picks", "/interactive"))
        c.picks.push_back({uint64_t(integer(p, "id", "/interactive/picks")), number(p, "x", "/interactive/picks"),
                           number(p, "y", "/interactive/picks")});
    return c;
}

nlohmann::json Heartbeat::toJson() const {
    nlohmann::json body = {{"passes", passes}, {"errorEstimate", optionalNumber(errorEstimate)}};
    if (passSeconds) body["passSeconds"] = *passSeconds;
    if (photonsPerSecond) body["photonsPerSecond"] = *photonsPerSecond;
    return body;
}

nlohmann::json HeartbeatReply::toJson() const {
    nlohmann::json out = {{"cancel", cancel}};
    if (expiresAt) out["expiresAt"] = *expiresAt;
    return out;
}

HeartbeatReply HeartbeatReply::fromJson(const nlohmann::json& j) {
    HeartbeatReply r;
    r.cancel = boolean(j, "cancel", "");
    if (j.contains("expiresAt")) r.expiresAt = integer(j, "expiresAt", "");
    return r;
}

}  // namespace pf::api
