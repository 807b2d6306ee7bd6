// The worker API's bodies (api/openapi.yaml, tag "workers"): WorkerRegistration,
// Worker, LeaseRequest, Lease, Heartbeat, HeartbeatReply. The server writes a Lease
// with toJson, the worker reads it with fromJson, which is strict: a missing or
// mistyped field is a WireError naming its JSON pointer, never a silent default.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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

// An interactive job's camera (issue 15): a pose in the file's coordinates (16 numbers,
// column-major, like RenderSettings::cameraTransform) and a vertical field of view in
// radians; either may be absent, keeping the settings' camera's. version counts the
// moves (0: never moved). The worker's camera poll also carries pending picks.
struct InteractiveCamera {
    int version = 0;
    std::optional<std::array<double, 16>> cameraTransform;
    std::optional<double> yfov;
    struct Pick {
        uint64_t id = 0;
        double x = 0, y = 0;  // pixel coordinates of the view, top-left origin
    };
    std::vector<Pick> picks;
    nlohmann::json toJson() const;
    static InteractiveCamera fromJson(const nlohmann::json& j);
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
    // Present for an interactive job: the newest camera, where a worker taking over starts.
    std::optional<InteractiveCamera> interactive;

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
