// When a progressive render stops, from its settings (api/render_settings.h): the
// pass count, the target error, the time limit. Written once, for `photonfarm render`
// and the worker alike.
#pragma once

#include <optional>
#include <string_view>

#include "api/render_settings.h"

namespace pf::api {

enum class StopReason { kNone, kPasses, kTargetError, kTimeLimit };

constexpr std::string_view toString(StopReason r) {
    switch (r) {
        case StopReason::kNone: return "none";
        case StopReason::kPasses: return "passes";
        case StopReason::kTargetError: return "targetError";
        case StopReason::kTimeLimit: return "timeLimit";
    }
    return "none";
}

// Whether the error estimate is judged after this many passes: it needs both halves
// (even and odd passes) equal, so only after even passes, from the fourth.
inline bool estimateDecides(const RenderSettings& s, int passes) {
    return s.targetError > 0 && passes >= 4 && passes % 2 == 0;
}

// Why to stop after `passes` passes (kNone: go on). errorEstimate: the reference-free
// relMSE after this pass, when known and finite.
inline StopReason stopAfterPass(const RenderSettings& s, int passes, std::optional<double> errorEstimate,
                                double elapsedSeconds) {
    // The target error and the time limit name the reason even on the last pass.
    if (estimateDecides(s, passes) && errorEstimate && *errorEstimate <= s.targetError) return StopReason::kTargetError;
    if (s.timeLimit > 0 && elapsedSeconds >= s.timeLimit) return StopReason::kTimeLimit;
    if (passes >= s.passes) return StopReason::kPasses;
    return StopReason::kNone;
}

}  // namespace pf::api
