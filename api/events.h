// The server-sent events of a job's or a batch's stream (api/openapi.yaml: Event):
// their names, and the bodies clients act on.
//   state     {state, previous, ...}          a job's state changed (the first: {state})
//   progress  a job: {passes, passesTotal, errorEstimate, lease, startPass};
//             a batch: {state, counts, passes, passesTotal, progress}
//   tile      {x, y, width, height, passes, url}   a new preview PNG
//   tiles     {pass, version, tileSize, width, height, tiles, url}
//   frame     {job, frame, state, previous}    a batch's frame changed state
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/states.h"

namespace pf::api {

enum class EventType { kState, kProgress, kTile, kTiles, kFrame };

constexpr std::string_view toString(EventType t) {
    switch (t) {
        case EventType::kState: return "state";
        case EventType::kProgress: return "progress";
        case EventType::kTile: return "tile";
        case EventType::kTiles: return "tiles";
        case EventType::kFrame: return "frame";
    }
    return "state";
}

inline std::optional<EventType> parseEventType(std::string_view name) {
    for (EventType t :
         {EventType::kState, EventType::kProgress, EventType::kTile, EventType::kTiles, EventType::kFrame})
        if (toString(t) == name) return t;
    return std::nullopt;
}

// A batch's jobs counted by state (BatchCounts in api/openapi.yaml): an object with
// every state's wire name, zero where the map has none.
inline nlohmann::json jobStateCounts(const std::map<JobState, int>& counts) {
    nlohmann::json out = nlohmann::json::object();
    for (JobState s : kAllJobStates) {
        auto it = counts.find(s);
        out[std::string(toString(s))] = it == counts.end() ? 0 : it->second;
    }
    return out;
}

// A job's state event: the new state, and the one before (absent in the first).
struct StateEvent {
    JobState state = JobState::kQueued;
    std::optional<JobState> previous;
    nlohmann::json toJson() const {
        nlohmann::json j = {{"state", std::string(toString(state))}};
        if (previous) j["previous"] = std::string(toString(*previous));
        return j;
    }
    // nullopt unless data holds a known state.
    static std::optional<StateEvent> fromJson(const nlohmann::json& data) {
        if (!data.is_object() || !data.contains("state") || !data["state"].is_string()) return std::nullopt;
        auto state = parseJobState(data["state"].get<std::string>());
        if (!state) return std::nullopt;
        StateEvent e{*state, std::nullopt};
        if (data.contains("previous") && data["previous"].is_string())
            e.previous = parseJobState(data["previous"].get<std::string>());
        return e;
    }
};

// A batch's frame event.
struct FrameEvent {
    std::string job;
    int frame = 0;
    JobState state = JobState::kQueued, previous = JobState::kQueued;
    nlohmann::json toJson() const {
        return {{"job", job}, {"frame", frame}, {"state", std::string(toString(state))},
                {"previous", std::string(toString(previous))}};
    }
    // nullopt unless data holds a frame index and a known state.
    static std::optional<FrameEvent> fromJson(const nlohmann::json& data) {
        if (!data.is_object() || !data.contains("frame") || !data["frame"].is_number_integer()) return std::nullopt;
        auto state = StateEvent::fromJson(data);
        if (!state) return std::nullopt;
        FrameEvent e;
        e.job = data.value("job", "");
        e.frame = data["frame"].get<int>();
        e.state = state->state;
        e.previous = state->previous.value_or(JobState::kQueued);
        return e;
    }
};

}  // namespace pf::api
