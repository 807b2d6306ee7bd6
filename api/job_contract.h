// The job and batch bodies of api/openapi.yaml (tags "jobs" and "batches"): what a
// client sends (JobCreate, BatchCreate with its FrameSpec) and what the server answers
// (Job, Batch, BatchResults, with their links). The server reads the create bodies and
// writes the views with these types, `photonfarm submit` writes the create bodies and
// reads the views, so every field name is spelled here and nowhere else in C++.
//
// fromJson is strict like Lease::fromJson: a field the schema does not name, a required
// field that is missing, or a value of the wrong type or outside its range is a
// ContractError naming the field's JSON pointer and the ErrorCode the server answers
// with (unknown_field, missing_field, wrong_type, out_of_range, invalid_label, ...).
// Where a schema lets a field be absent the reader takes null as absent too, as the
// server always has. What only the server can judge (does the scene exist, has it that
// camera, is the request within this server's limits) is the server's.
//
// Each type's kFields lists its properties; tests/unit/api/contract_test.cpp compares
// every list with the schema's properties in api/openapi.yaml, and toJson with it.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/error_code.h"
#include "api/states.h"
#include "api/worker_protocol.h"

namespace pf::api {

// A body field that breaks the contract: the code the server answers with, the field's
// JSON pointer, and the details of the error body ({"pointer": ...} or {"fields": [...]}).
class ContractError : public WireError {
public:
    ContractError(ErrorCode code, std::string pointer, const std::string& message, nlohmann::json details = nullptr,
                  SourceLocation where = SourceLocation::current());
    ErrorCode code() const { return m_code; }
    const std::string& pointer() const { return m_pointer; }
    const nlohmann::json& details() const { return m_details; }
    // 400 for a body of the wrong shape, 422 for a value outside what the schema allows.
    int httpStatus() const;

private:
    ErrorCode m_code;
    std::string m_pointer;
    nlohmann::json m_details;
};

// Labels (api/openapi.yaml: Labels): at most kMaxLabels string → string pairs, keys
// 1..kMaxLabelKey of [A-Za-z0-9._/-], values at most kMaxLabelValue characters.
using Labels = std::map<std::string, std::string>;
constexpr size_t kMaxLabels = 32, kMaxLabelKey = 63, kMaxLabelValue = 256;
bool isLabelKey(std::string_view key);
// Labels at pointer (null: none); ContractError for wrong types and broken limits.
Labels labelsFromJson(const nlohmann::json& j, const std::string& pointer);

// Limits of the create bodies (the schemas' minimum, maximum and maxLength).
constexpr int kMinPriority = -100, kMaxPriority = 100;
constexpr size_t kMaxNameLength = 200, kMaxSceneIdLength = 64;
constexpr int kMaxAnimationIndex = 1 << 20;

// The frames of a batch (FrameSpec): exactly one of cameras, transforms, animation.
struct FrameSpec {
    struct Cameras {
        bool all = false;             // "all": every camera of the scene
        std::vector<int64_t> indices;  // else these (repeats allowed)
    };
    using Transform = std::array<double, 16>;  // camera-to-world, column-major
    // FrameAnimation: frames at start, start + 1/fps, ... up to end.
    struct Animation {
        static constexpr std::string_view kFields[] = {"start", "end", "fps", "index"};
        std::optional<double> start, end;  // absent: the span of the chosen animation
        double fps = 0;
        std::optional<int> index;  // absent: -1, every animation together
        int indexOrAll() const { return index.value_or(-1); }
    };
    static constexpr std::string_view kFields[] = {"cameras", "transforms", "animation"};

    std::optional<Cameras> cameras;
    std::optional<std::vector<Transform>> transforms;
    std::optional<Animation> animation;

    nlohmann::json toJson() const;
    // at: where the frames sit in the request ("/frames").
    static FrameSpec fromJson(const nlohmann::json& j, const std::string& at = "/frames");
};

// What JobCreate and BatchCreate share.
struct CreateCommon {
    std::string scene;                                    // required
    nlohmann::json settings = nlohmann::json::object();   // RenderSettings as sent (an object)
    std::optional<int> priority;                          // absent: 0
    std::optional<std::string> name;                      // absent: ""
    Labels labels;
    int priorityOrDefault() const { return priority.value_or(0); }
};

struct JobCreate : CreateCommon {
    static constexpr std::string_view kFields[] = {"scene", "settings", "priority", "name", "labels", "interactive"};
    std::optional<bool> interactive;  // absent: false
    nlohmann::json toJson() const;
    static JobCreate fromJson(const nlohmann::json& j);
};

struct BatchCreate : CreateCommon {
    static constexpr std::string_view kFields[] = {"scene", "settings", "priority", "name", "labels", "frames"};
    FrameSpec frames;
    nlohmann::json toJson() const;
    static BatchCreate fromJson(const nlohmann::json& j);
};

// Job.links (JobLinks): where a client goes next; the optional ones only when there is
// something there.
struct JobLinks {
    static constexpr std::string_view kFields[] = {"self",    "events",    "camera",   "frame",
                                                   "preview", "resultExr", "resultPng"};
    std::string self, events;
    std::optional<std::string> camera, frame;           // interactive jobs
    std::optional<std::string> preview;                 // once a preview was uploaded
    std::optional<std::string> resultExr, resultPng;    // once done
    // self and events of the job with this id, nothing else.
    static JobLinks of(const std::string& jobId);
    nlohmann::json toJson() const;
    static JobLinks fromJson(const nlohmann::json& j, const std::string& at = "/links");
};

// A job as the server answers it (Job).
struct Job {
    static constexpr std::string_view kFields[] = {
        "id",       "name",           "scene",     "owner",       "state",    "priority",     "settings",
        "passes",   "passesTotal",    "samplesPerPixel", "photonsPerPass", "checkpointPasses", "failures",
        "elapsedSeconds", "createdAt", "worker",   "error",       "errorEstimate", "warnings", "labels",
        "batch",    "frame",          "interactive", "camera",   "view",         "links"};
    std::string id, name, scene, owner;
    JobState state = JobState::kQueued;
    int priority = 0;
    nlohmann::json settings = nlohmann::json::object();  // RenderSettings, every field
    int passes = 0, passesTotal = 0, samplesPerPixel = 0;
    std::optional<int64_t> photonsPerPass;  // null: "auto"
    int checkpointPasses = 0, failures = 0;
    double elapsedSeconds = 0;
    int64_t createdAt = 0;  // ms since the Unix epoch
    std::optional<std::string> worker, error;
    std::optional<double> errorEstimate;
    std::vector<std::string> warnings;
    Labels labels;
    std::optional<std::string> batch;
    std::optional<int> frame;
    bool interactive = false;
    // Interactive jobs only (absent otherwise): the newest camera, and where the worker's
    // view starts (InteractiveView; null until a worker leased the job).
    std::optional<InteractiveCamera> camera;
    std::optional<nlohmann::json> view;
    JobLinks links;

    nlohmann::json toJson() const;
    static Job fromJson(const nlohmann::json& j);
};

// Batch.links (BatchLinks).
struct BatchLinks {
    static constexpr std::string_view kFields[] = {"self", "events", "results", "zip", "jobs"};
    std::string self, events, results, zip, jobs;
    static BatchLinks of(const std::string& batchId);
    nlohmann::json toJson() const;
    static BatchLinks fromJson(const nlohmann::json& j, const std::string& at = "/links");
};

// A batch as the server answers it (Batch).
struct Batch {
    static constexpr std::string_view kFields[] = {
        "id",     "name",   "scene",       "state",    "priority", "labels",         "owner",
        "settings", "frames", "jobs",      "counts",   "passes",   "passesTotal",    "progress",
        "elapsedSeconds", "createdAt", "cancelledAt", "links"};
    std::string id, name, scene;
    BatchState state = BatchState::kQueued;
    int priority = 0;
    Labels labels;
    std::string owner;
    nlohmann::json settings = nlohmann::json::object();  // as submitted, before each frame's override
    int frames = 0;
    std::optional<std::vector<std::string>> jobs;  // job ids in frame order; absent in listings
    std::map<JobState, int> counts;                // every state on the wire, zero where absent here
    int64_t passes = 0, passesTotal = 0;
    double progress = 0;
    double elapsedSeconds = 0;
    int64_t createdAt = 0;
    std::optional<int64_t> cancelledAt;
    BatchLinks links;

    nlohmann::json toJson() const;
    static Batch fromJson(const nlohmann::json& j);
};

// One frame of BatchResults (BatchResultFrame).
struct BatchResultFrame {
    static constexpr std::string_view kFields[] = {"frame", "job", "state", "name", "resultExr", "resultPng"};
    int frame = 0;
    std::string job;
    JobState state = JobState::kQueued;
    std::string name;  // its file name in results.zip
    std::optional<std::string> resultExr, resultPng;
    nlohmann::json toJson() const;
    static BatchResultFrame fromJson(const nlohmann::json& j, const std::string& at);
};

struct BatchResults {
    static constexpr std::string_view kFields[] = {"batch", "state", "zip", "frames"};
    std::string batch;
    BatchState state = BatchState::kQueued;
    std::string zip;
    std::vector<BatchResultFrame> frames;
    nlohmann::json toJson() const;
    static BatchResults fromJson(const nlohmann::json& j);
};

}  // namespace pf::api
