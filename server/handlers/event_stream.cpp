#include "handlers/event_stream.h"

#include <chrono>
#include <cstdlib>
#include <memory>
#include <thread>

#include "handlers/api_error.h"

namespace pf::server {

int64_t lastEventId(const httplib::Request& req) {
    std::string text = req.get_header_value("Last-Event-ID");
    if (text.empty() && req.has_param("lastEventId")) text = req.get_param_value("lastEventId");
    if (text.empty()) return 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (*end || v < 0) throw ApiError(400, ErrorCode::kInvalidHeader, "Last-Event-ID must be a non-negative integer");
    return v;
}

void streamStoredEvents(Context& ctx, httplib::Response& res, const std::string& streamId, int64_t after,
                        std::function<bool()> finished) {
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");  // no buffering proxy between us and the browser
    auto last = std::make_shared<int64_t>(after);
    auto idleSince = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    res.set_chunked_content_provider(
        "text/event-stream", [&ctx, streamId, last, idleSince, finished](size_t, httplib::DataSink& sink) {
            const bool done = finished();  // before the read: the final events are never missed
            const std::vector<EventRecord> events = ctx.jobs.eventsAfter(streamId, *last);
            for (const auto& e : events) {
                const std::string text =
                    "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data.dump() + "\n\n";
                if (!sink.write(text.data(), text.size())) return false;
                *last = e.id;
            }
            if (events.empty()) {
                if (done || ctx.stopping) {
                    sink.done();
                    return true;
                }
                if (std::chrono::steady_clock::now() - *idleSince > std::chrono::seconds(10)) {
                    const std::string ping = ": keep-alive\n\n";  // proxies close silent streams
                    if (!sink.write(ping.data(), ping.size())) return false;
                    *idleSince = std::chrono::steady_clock::now();
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            } else {
                *idleSince = std::chrono::steady_clock::now();
            }
            return sink.is_writable();
        });
}

}  // namespace pf::server
