// The worker API's bodies (api/openapi.yaml, tag "workers"): WorkerRegistration,
// Worker, LeaseRequest, Lease, Heartbeat, HeartbeatReply. The server writes a Lease
// with toJson, the worker reads it with fromJson, which is strict: a missing or
// mistyped field is a WireError naming its JSON pointer, never a silent default.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace pf::api {

// A body that does not follow the contract.
class WireError : public Error {
public:
    using Error::Error;
};

struct WorkerRegistration {
    std::string name, eglDevice, glRenderer;
    bool software = false;
    nlohmann::json toJson() const;
};

// The server's answer to a registration (Worker).
struct WorkerInfo {
    std::string id, name, eglDevice, glRenderer;
    bool software = false;
    nlohmann::json toJson() const;
    static WorkerInfo fromJson(const nlohmann::json& j);
};

struct LeaseRequest {
    std::string worker;
    int waitSeconds = 0;
    nlohmann::json toJson() const;
};

struct Lease {
    struct Job {
        std::string id;
        nlohmann::json settings;  // RenderSettings (api/render_settings.h) as sent
        int passesTotal = 0;
    };
    struct Scene {
        std::string id, format, url;
    };
    struct Checkpoint {
        std::string url;
        int passes = 0;
    };
    std::string id;
    int64_t expiresAt = 0;  // ms since the Unix epoch
    double ttlSeconds = 0;
    Job job;
    Scene scene;
    std::optional<Checkpoint> checkpoint;  // resume from it when present

    nlohmann::json toJson() const;
    static Lease fromJson(const nlohmann::json& j);
};

struct Heartbeat {
    int passes = 0;
    std::optional<double> errorEstimate;
    // The pass just finished, for /metrics; sent only when known.
    std::optional<double> passSeconds, photonsPerSecond;
    nlohmann::json toJson() const;
};

struct HeartbeatReply {
    bool cancel = false;
    std::optional<int64_t> expiresAt;  // absent when cancel
    nlohmann::json toJson() const;
    static HeartbeatReply fromJson(const nlohmann::json& j);
};

}  // namespace pf::api
