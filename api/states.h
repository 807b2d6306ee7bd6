// Job and batch states (api/openapi.yaml: JobState, BatchState), one enum each, with
// their wire names. The transitions between job states are server/jobs/transitions.h.
#pragma once

#include <optional>
#include <string_view>

namespace pf::api {

// queued → leased → running → done | failed | cancelled (a lease that expires or
// fails goes back to queued while retries are left).
enum class JobState { kQueued, kLeased, kRunning, kDone, kFailed, kCancelled };

// queued: no frame started; running: some frame live; done, failed, cancelled: every
// frame so; partial: finished, mixed.
enum class BatchState { kQueued, kRunning, kDone, kFailed, kCancelled, kPartial };

inline constexpr JobState kAllJobStates[] = {JobState::kQueued, JobState::kLeased, JobState::kRunning,
                                             JobState::kDone,   JobState::kFailed, JobState::kCancelled};
inline constexpr BatchState kAllBatchStates[] = {BatchState::kQueued, BatchState::kRunning,
                                                 BatchState::kDone,   BatchState::kFailed,
                                                 BatchState::kCancelled, BatchState::kPartial};

constexpr std::string_view toString(JobState s) {
    switch (s) {
        case JobState::kQueued: return "queued";
        case JobState::kLeased: return "leased";
        case JobState::kRunning: return "running";
        case JobState::kDone: return "done";
        case JobState::kFailed: return "failed";
        case JobState::kCancelled: return "cancelled";
    }
    return "failed";
}

constexpr std::string_view toString(BatchState s) {
    switch (s) {
        case BatchState::kQueued: return "queued";
        case BatchState::kRunning: return "running";
        case BatchState::kDone: return "done";
        case BatchState::kFailed: return "failed";
        case BatchState::kCancelled: return "cancelled";
        case BatchState::kPartial: return "partial";
    }
    return "failed";
}

inline std::optional<JobState> parseJobState(std::string_view name) {
    for (JobState s : kAllJobStates)
        if (toString(s) == name) return s;
    return std::nullopt;
}

inline std::optional<BatchState> parseBatchState(std::string_view name) {
    for (BatchState s : kAllBatchStates)
        if (toString(s) == name) return s;
    return std::nullopt;
}

// done, failed and cancelled: nothing happens to the job any more.
constexpr bool isFinished(JobState s) {
    return s == JobState::kDone || s == JobState::kFailed || s == JobState::kCancelled;
}

}  // namespace pf::api
