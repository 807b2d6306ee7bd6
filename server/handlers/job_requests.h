// What job and batch creation share: settings read through RenderSettings::fromJson
// (errors as 400/422 naming a JSON pointer), the server's own limits on them, labels,
// and the Idempotency-Key header.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/render_settings.h"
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

// Labels: at most kMaxLabels string → string pairs; keys 1..63 of [A-Za-z0-9._/-],
// values at most 256 characters. 400 for wrong types, 422 for broken limits.
constexpr size_t kMaxLabels = 32, kMaxLabelKey = 63, kMaxLabelValue = 256;
nlohmann::json readLabels(const nlohmann::json& body);
bool isLabelKey(const std::string& key);
// ?label=k=v (repeatable) as (k, v) pairs; 400 when one is not k=v.
std::vector<std::pair<std::string, std::string>> labelFilters(const httplib::Request& req);

std::string idempotencyKey(const httplib::Request& req);

// A job limit of the state machine (JobLimitError) as the answer: 503 with Retry-After
// when the whole queue is full, 429 with Retry-After when the caller has too many.
[[noreturn]] void throwJobLimit(httplib::Response& res, const Caller& caller, const JobLimitError& e);

}  // namespace pf::server
