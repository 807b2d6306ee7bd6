// The one admission path of POST /api/v1/jobs and POST /api/v1/batches: the body read
// as its api/ type (api/job_contract.h; a ContractError answered 400 or 422 with its
// pointer), the scene the caller's own, the caller's Idempotency-Key, settings read
// through RenderSettings::fromJson (errors as 400/422 naming a JSON pointer) and held to
// the server's own limits, the job limits answered 429/503, and the answer: 201 with
// Location, or 200 with Idempotent-Replayed for a replayed key.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/job_contract.h"
#include "api/render_settings.h"
#include "handlers/api_error.h"
#include "router.h"
#include "server_config.h"
#include "store/catalog.h"

namespace pf::server {

// pointerPrefix names where the settings sit in the request ("/settings").
RenderSettings readSettings(const nlohmann::json& settings, const std::string& pointerPrefix = "/settings");
void checkLimits(const ServerConfig& config, const RenderSettings& settings);

// 422 when the job's device memory (api/device_memory.h, from the scene record's
// counts and the settings) exceeds --device-memory-mb: no worker could render it.
void checkDeviceMemory(const ServerConfig& config, const SceneRecord& scene, const RenderSettings& settings);

// ?label=k=v (repeatable) as (k, v) pairs; 400 when one is not k=v.
std::vector<std::pair<std::string, std::string>> labelFilters(const httplib::Request& req);

// The request's body as JobCreate or BatchCreate: 400 invalid_json when it is no JSON
// object, else what the type's fromJson refuses, with its code and pointer.
template <class Create>
Create readCreateBody(const httplib::Request& req) {
    const nlohmann::json body = parseJsonObject(req);
    try {
        return Create::fromJson(body);
    } catch (const api::ContractError& e) {
        throw ApiError(e.httpStatus(), e.code(), e.what(), e.details());
    }
}

// Who creates, from what scene, under which key and limits.
struct Admission {
    Caller caller;
    SceneRecord scene;
    std::string idempotencyKey;  // "client\nkey" (keys are per client); empty: none
    int maxActiveForOwner = 0, maxQueued = 0;

    // What NewJob and NewBatch (jobs/records.h) take from the admission and the body.
    template <class New>
    New record(const api::CreateCommon& body) const {
        New n;
        n.sceneId = scene.id;
        n.name = body.name.value_or("");
        n.priority = body.priorityOrDefault();
        n.labels = body.labels;
        n.idempotencyKey = idempotencyKey;
        n.owner = caller.client;
        n.maxActiveForOwner = maxActiveForOwner;
        n.maxQueued = maxQueued;
        return n;
    }
};

// 422 unknown_scene unless body.scene names an uploaded scene the caller may use (another
// client's scene is answered like a missing one); 400 for an Idempotency-Key too long.
Admission admit(Context& ctx, const httplib::Request& req, const api::CreateCommon& body);

// A job limit of the state machine (JobLimitError) as the answer: 503 with Retry-After
// when the whole queue is full, 429 with Retry-After when the caller has too many.
[[noreturn]] void throwJobLimit(httplib::Response& res, const Caller& caller, const JobLimitError& e);

// create() (the state machine's create or createBatch) with its job limits answered.
template <class Create>
auto createWithinLimits(httplib::Response& res, const Admission& a, Create&& create) -> decltype(create()) {
    try {
        return create();
    } catch (const JobLimitError& e) {
        throwJobLimit(res, a.caller, e);
    }
}

// The answer to a create: 201 (and the queue woken) for a new record, 200 with
// Idempotent-Replayed for a replayed key; Location is self.
void sendCreated(Context& ctx, httplib::Response& res, bool created, const std::string& self,
                 const nlohmann::json& view);

std::string idempotencyKey(const httplib::Request& req);

}  // namespace pf::server
