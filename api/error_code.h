// The error codes of the one error body (STYLE.md rule 10),
//   {"error": {"code": "...", "message": "...", "details": ...}}
// one enum for the server that sends them and the clients that read them. The list is
// also the `enum` of Error.error.code in api/openapi.yaml; tests/unit/api checks that
// the two agree.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace pf::api {

// X(enumerator, wire name)
#define PF_API_ERROR_CODES(X)                        \
    X(kInvalidJson, "invalid_json")                  \
    X(kUnknownField, "unknown_field")                \
    X(kMissingField, "missing_field")                \
    X(kWrongType, "wrong_type")                      \
    X(kInvalidParameter, "invalid_parameter")        \
    X(kInvalidHeader, "invalid_header")              \
    X(kInvalidSettings, "invalid_settings")          \
    X(kOutOfRange, "out_of_range")                   \
    X(kLimitExceeded, "limit_exceeded")              \
    X(kInvalidLabel, "invalid_label")                \
    X(kTooManyLabels, "too_many_labels")             \
    X(kEmptyBody, "empty_body")                      \
    X(kMissingPart, "missing_part")                  \
    X(kBadRequest, "bad_request")                    \
    X(kHttpError, "http_error")                      \
    X(kMethodNotAllowed, "method_not_allowed")       \
    X(kInvalidScene, "invalid_scene")                \
    X(kUnknownScene, "unknown_scene")                \
    X(kTooLarge, "too_large")                        \
    X(kInvalidPath, "invalid_path")                  \
    X(kInvalidZip, "invalid_zip")                    \
    X(kTooManyFiles, "too_many_files")               \
    X(kCompressionRatio, "compression_ratio")        \
    X(kSymlink, "symlink")                           \
    X(kNestedArchive, "nested_archive")              \
    X(kNoSceneFile, "no_scene_file")                 \
    X(kSeveralSceneFiles, "several_scene_files")     \
    X(kUnauthorized, "unauthorized")                 \
    X(kForbidden, "forbidden")                       \
    X(kNotFound, "not_found")                        \
    X(kConflict, "conflict")                         \
    X(kNotReady, "not_ready")                        \
    X(kJobCancelled, "job_cancelled")                \
    X(kLeaseExpired, "lease_expired")                \
    X(kLeaseEnded, "lease_ended")                    \
    X(kUnknownWorker, "unknown_worker")              \
    X(kWorkerQuarantined, "worker_quarantined")      \
    X(kTooManyPreviews, "too_many_previews")         \
    X(kTooManyTiles, "too_many_tiles")               \
    X(kInvalidTiles, "invalid_tiles")                \
    X(kInvalidPng, "invalid_png")                    \
    X(kInvalidExr, "invalid_exr")                    \
    X(kInvalidCheckpoint, "invalid_checkpoint")      \
    X(kTooManyJobs, "too_many_jobs")                 \
    X(kQueueFull, "queue_full")                      \
    X(kStoreBusy, "store_busy")                      \
    X(kInsufficientStorage, "insufficient_storage")  \
    X(kShuttingDown, "shutting_down")                \
    X(kUnknownBatch, "unknown_batch")                \
    X(kNoCameras, "no_cameras")                      \
    X(kUnknownCamera, "unknown_camera")              \
    X(kNoAnimations, "no_animations")                \
    X(kUnknownAnimation, "unknown_animation")        \
    X(kInvalidFrames, "invalid_frames")              \
    X(kNoFrames, "no_frames")                        \
    X(kTooManyFrames, "too_many_frames")             \
    X(kSceneFixed, "scene_fixed")                    \
    X(kInternal, "internal")

enum class ErrorCode {
#define PF_API_ERROR_ENUMERATOR(e, name) e,
    PF_API_ERROR_CODES(PF_API_ERROR_ENUMERATOR)
#undef PF_API_ERROR_ENUMERATOR
};

// The wire name: ErrorCode::kNotFound → "not_found".
constexpr std::string_view toString(ErrorCode code) {
    switch (code) {
#define PF_API_ERROR_NAME(e, name) \
    case ErrorCode::e:             \
        return name;
        PF_API_ERROR_CODES(PF_API_ERROR_NAME)
#undef PF_API_ERROR_NAME
    }
    return "internal";
}

// The code of a wire name; nullopt for a name this build does not know.
inline std::optional<ErrorCode> parseErrorCode(std::string_view name) {
#define PF_API_ERROR_PARSE(e, text) \
    if (name == text) return ErrorCode::e;
    PF_API_ERROR_CODES(PF_API_ERROR_PARSE)
#undef PF_API_ERROR_PARSE
    return std::nullopt;
}

// Every code, in the order above (for the spec check and documentation).
inline constexpr ErrorCode kAllErrorCodes[] = {
#define PF_API_ERROR_ALL(e, name) ErrorCode::e,
    PF_API_ERROR_CODES(PF_API_ERROR_ALL)
#undef PF_API_ERROR_ALL
};

}  // namespace pf::api
