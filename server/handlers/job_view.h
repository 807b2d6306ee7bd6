// The Job schema of api/openapi.yaml, shared by the job and lease handlers.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

#include "router.h"

namespace pf::server {

inline nlohmann::json jobJson(Context& ctx, const JobRecord& j) {
    const int64_t end = j.finishedMs ? *j.finishedMs : ctx.clock.nowMs();
    const std::string base = "/api/v1/jobs/" + j.id;
    nlohmann::json out = {
        {"id", j.id},
        {"name", j.name},
        {"scene", j.sceneId},
        {"owner", j.owner},
        {"state", std::string(api::toString(j.state))},
        {"priority", j.priority},
        {"settings", j.settings},
        {"passes", j.passesDone},
        {"passesTotal", j.passesTotal},
        {"samplesPerPixel", j.passesDone},
        // null for "auto": the count grows with the passes (worker/render/photon_budget.h).
        {"photonsPerPass", j.settings.contains("photons") && j.settings["photons"].is_number_integer()
                               ? j.settings["photons"]
                               : nlohmann::json()},
        {"checkpointPasses", j.checkpointPasses},
        {"failures", j.failures},
        {"elapsedSeconds", j.startedMs ? double(end - *j.startedMs) / 1000.0 : 0.0},
        {"createdAt", j.createdMs},
        {"worker", j.workerId.empty() ? nlohmann::json() : nlohmann::json(j.workerId)},
        {"error", j.errorMessage.empty() ? nlohmann::json() : nlohmann::json(j.errorMessage)},
        {"errorEstimate", j.errorEstimate && std::isfinite(*j.errorEstimate) ? nlohmann::json(*j.errorEstimate)
                                                                             : nlohmann::json()},
        {"warnings", nlohmann::json::array()},
        {"labels", j.labels},
        {"batch", j.batchId.empty() ? nlohmann::json() : nlohmann::json(j.batchId)},
        {"frame", j.frame ? nlohmann::json(*j.frame) : nlohmann::json()},
        {"links", {{"self", base}, {"events", base + "/events"}}},
    };
    out["interactive"] = j.interactive;
    if (j.interactive) {
        nlohmann::json camera = j.camera.is_object() ? j.camera : nlohmann::json{{"cameraTransform", nullptr}, {"yfov", nullptr}};
        camera["version"] = j.cameraVersion;
        camera["picks"] = nlohmann::json::array();
        out["camera"] = camera;
        out["view"] = ctx.interactive.view(j.id);
        out["links"]["camera"] = base + "/camera";
        out["links"]["frame"] = base + "/frame";
    }
    if (auto scene = ctx.catalog.scene(j.sceneId)) out["warnings"] = scene->warnings;
    if (j.hasPreview) out["links"]["preview"] = base + "/preview.png";
    if (j.hasResult) {
        out["links"]["resultExr"] = base + "/result.exr";
        out["links"]["resultPng"] = base + "/result.png";
    }
    return out;
}

}  // namespace pf::server
