// The job lifecycle as pure functions — no SQL, no clock, no I/O — so that it is unit
// tested on its own (tests/unit/server/transitions_test.cpp). JobStateMachine
// (job_state_machine.h) stores what these decide:
//
//   queued ──lease──▶ leased ──first heartbeat──▶ running ──complete──▶ done
//     ▲                 │                           │
//     └──lease lost (failed or expired), failures < retry limit──┘──▶ failed (at the limit)
//   queued | leased | running ──cancel──▶ cancelled
//   leased | running ──worker revoked──▶ queued (no failure counted: the job did nothing wrong)
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "api/states.h"

namespace pf::server {

using api::BatchState;
using api::JobState;

// What happens to a job.
enum class JobEvent { kLease, kFirstHeartbeat, kComplete, kLeaseLost, kWorkerRevoked, kCancel };

// The state a job in `from` moves to on `event`; nullopt when the event does not apply
// to that state. failures: the job's failures counting this one (kLeaseLost only).
constexpr std::optional<JobState> transition(JobState from, JobEvent event, int failures = 0, int retryLimit = 0) {
    const bool live = from == JobState::kLeased || from == JobState::kRunning;
    switch (event) {
        case JobEvent::kLease:
            if (from == JobState::kQueued) return JobState::kLeased;
            return std::nullopt;
        case JobEvent::kFirstHeartbeat:
            if (from == JobState::kLeased) return JobState::kRunning;
            return std::nullopt;
        case JobEvent::kComplete:
            if (live) return JobState::kDone;
            return std::nullopt;
        case JobEvent::kLeaseLost:
            if (live) return failures < retryLimit ? JobState::kQueued : JobState::kFailed;
            return std::nullopt;
        case JobEvent::kWorkerRevoked:
            if (live) return JobState::kQueued;
            return std::nullopt;
        case JobEvent::kCancel:
            if (!api::isFinished(from)) return JobState::kCancelled;
            return std::nullopt;
    }
    return std::nullopt;
}

// How a worker's call about a lease is answered.
enum class LeaseStatus {
    kOk,
    kUnknown,    // no such lease (or its job was deleted): 404
    kExpired,    // it ran out and the job went back to the queue: 410
    kMovedOn,    // released, done or failed: 409
    kCancelled,  // the job was cancelled: heartbeat answers {"cancel": true}
};

// A lease's own state as stored (leases.state): active until the worker completes it
// (done) or fails it, it runs out (expired), its job is cancelled or its worker's token
// is revoked (revoked). Server-internal:
// the wire knows leases only as live or gone (LeaseStatus).
enum class LeaseState { kActive, kDone, kFailed, kExpired, kCancelled, kRevoked };

inline constexpr LeaseState kAllLeaseStates[] = {LeaseState::kActive,  LeaseState::kDone,      LeaseState::kFailed,
                                                 LeaseState::kExpired, LeaseState::kCancelled, LeaseState::kRevoked};

// The names leases.state holds.
constexpr std::string_view toString(LeaseState s) {
    switch (s) {
        case LeaseState::kActive: return "active";
        case LeaseState::kDone: return "done";
        case LeaseState::kFailed: return "failed";
        case LeaseState::kExpired: return "expired";
        case LeaseState::kCancelled: return "cancelled";
        case LeaseState::kRevoked: return "revoked";
    }
    return "failed";
}

constexpr std::optional<LeaseState> parseLeaseState(std::string_view name) {
    for (LeaseState s : kAllLeaseStates)
        if (toString(s) == name) return s;
    return std::nullopt;
}

// A lease judged at nowMs from its state and expiry. expireNow: it is still marked
// active but ran out, so the caller must expire it (and requeue or fail its job).
struct LeaseVerdict {
    LeaseStatus status = LeaseStatus::kOk;
    bool expireNow = false;
};

constexpr LeaseVerdict judgeLease(LeaseState state, int64_t expiresMs, int64_t nowMs) {
    switch (state) {
        case LeaseState::kCancelled: return {LeaseStatus::kCancelled, false};
        case LeaseState::kExpired: return {LeaseStatus::kExpired, false};
        case LeaseState::kDone:
        case LeaseState::kFailed:
        case LeaseState::kRevoked: return {LeaseStatus::kMovedOn, false};
        case LeaseState::kActive: break;
    }
    if (expiresMs <= nowMs) return {LeaseStatus::kExpired, true};
    return {LeaseStatus::kOk, false};
}

// A batch's state from its jobs' states: finished ones that all agree name it, a mixed
// finish is partial; while any is live it is running once one has started (or finished).
inline BatchState batchState(const std::map<JobState, int>& counts, int total) {
    auto n = [&](JobState s) {
        auto it = counts.find(s);
        return it == counts.end() ? 0 : it->second;
    };
    const int live = n(JobState::kQueued) + n(JobState::kLeased) + n(JobState::kRunning);
    const int finished = n(JobState::kDone) + n(JobState::kFailed) + n(JobState::kCancelled);
    if (live > 0) return live == n(JobState::kQueued) && finished == 0 ? BatchState::kQueued : BatchState::kRunning;
    if (n(JobState::kDone) == total) return BatchState::kDone;
    if (n(JobState::kFailed) == total) return BatchState::kFailed;
    if (n(JobState::kCancelled) == total) return BatchState::kCancelled;
    return BatchState::kPartial;
}

// The passes a job counts towards its batch: a done frame counts all of them (one may
// stop early on its target error).
constexpr int64_t countedPasses(JobState state, int passesDone, int passesTotal) {
    return state == JobState::kDone ? passesTotal : passesDone;
}

}  // namespace pf::server
