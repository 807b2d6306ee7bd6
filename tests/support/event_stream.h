// Reading a server-sent event stream (a job's or a batch's events) the way a client
// does: blocks of "id:", "event:" and "data:" lines ended by a blank line; comments
// (keep-alives) skipped.
#pragma once

#include <cstdint>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace pf::test {

struct SseEvent {
    int64_t id = 0;
    std::string type;
    nlohmann::json data;
};

// GETs path (after > 0: with Last-Event-ID) and reads events until the stream ends or
// stop, given each event as it arrives, answers true; returns those read.
inline std::vector<SseEvent> readEvents(httplib::Client& c, const std::string& path, int64_t after = 0,
                                        const std::function<bool(const SseEvent&)>& stop = {}) {
    std::vector<SseEvent> events;
    std::string buffer;
    httplib::Headers headers;
    if (after > 0) headers.emplace("Last-Event-ID", std::to_string(after));
    c.Get(path.c_str(), headers, [&](const char* data, size_t n) {
        buffer.append(data, n);
        size_t end;
        while ((end = buffer.find("\n\n")) != std::string::npos) {
            std::istringstream block(buffer.substr(0, end));
            buffer.erase(0, end + 2);
            SseEvent e;
            std::string line;
            while (std::getline(block, line)) {
                if (line.rfind("id: ", 0) == 0) e.id = std::stoll(line.substr(4));
                if (line.rfind("event: ", 0) == 0) e.type = line.substr(7);
                if (line.rfind("data: ", 0) == 0) e.data = nlohmann::json::parse(line.substr(6));
            }
            if (e.type.empty()) continue;  // a keep-alive comment
            events.push_back(e);
            if (stop && stop(events.back())) return false;
        }
        return true;
    });
    return events;
}

// The job's events (GET /api/v1/jobs/{id}/events).
inline std::vector<SseEvent> readJobEvents(httplib::Client& c, const std::string& job, int64_t after = 0,
                                           const std::function<bool(const SseEvent&)>& stop = {}) {
    return readEvents(c, "/api/v1/jobs/" + job + "/events", after, stop);
}

}  // namespace pf::test
