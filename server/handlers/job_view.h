// A job record as the Job of api/openapi.yaml (api::Job), shared by the job handlers.
#pragma once

#include <cmath>

#include "api/job_contract.h"
#include "router.h"

namespace pf::server {

inline api::Job jobView(Context& ctx, const JobRecord& j) {
    const int64_t end = j.finishedMs ? *j.finishedMs : ctx.clock.nowMs();
    api::Job out;
    out.id = j.id;
    out.name = j.name;
    out.scene = j.sceneId;
    out.owner = j.owner;
    out.state = j.state;
    out.priority = j.priority;
    out.settings = j.settings;
    out.passes = j.passesDone;
    out.passesTotal = j.passesTotal;
    out.samplesPerPixel = j.passesDone;
    // null for "auto": the count grows with the passes (worker/render/photon_budget.h).
    if (j.settings.contains("photons") && j.settings["photons"].is_number_integer())
        out.photonsPerPass = j.settings["photons"].get<int64_t>();
    out.checkpointPasses = j.checkpointPasses;
    out.failures = j.failures;
    out.elapsedSeconds = j.startedMs ? double(end - *j.startedMs) / 1000.0 : 0.0;
    out.createdAt = j.createdMs;
    if (!j.workerId.empty()) out.worker = j.workerId;
    if (!j.errorMessage.empty()) out.error = j.errorMessage;
    if (j.errorEstimate && std::isfinite(*j.errorEstimate)) out.errorEstimate = *j.errorEstimate;
    if (auto scene = ctx.catalog.scene(j.sceneId)) out.warnings = scene->warnings;
    out.labels = j.labels.get<api::Labels>();
    if (!j.batchId.empty()) out.batch = j.batchId;
    out.frame = j.frame;
    out.interactive = j.interactive;
    out.links = api::JobLinks::of(j.id);
    if (j.interactive) {
        // The stored camera is a CameraUpdate (null before the first move).
        nlohmann::json camera =
            j.camera.is_object() ? j.camera : nlohmann::json{{"cameraTransform", nullptr}, {"yfov", nullptr}};
        camera["version"] = j.cameraVersion;
        camera["picks"] = nlohmann::json::array();
        out.camera = api::InteractiveCamera::fromJson(camera);
        out.view = ctx.interactive.view(j.id);
        out.links.camera = out.links.self + "/camera";
        out.links.frame = out.links.self + "/frame";
    }
    if (j.hasPreview) out.links.preview = out.links.self + "/preview.png";
    if (j.hasResult) {
        out.links.resultExr = out.links.self + "/result.exr";
        out.links.resultPng = out.links.self + "/result.png";
    }
    return out;
}

}  // namespace pf::server
