// A job's events as server-sent events (api/openapi.yaml: Event): every stored event
// with an id greater than Last-Event-ID (header, or ?lastEventId= for clients that
// cannot set headers), then new ones as they are stored, until the job is finished
// and everything has been sent. Events live in SQLite, so a client that reconnects —
// even to a restarted server — resumes exactly where it stopped.
#include <chrono>
#include <cstdlib>
#include <thread>

#include "handlers/api_error.h"
#include "router.h"
#include "store/ids.h"

namespace pf::server {
namespace {

int64_t lastEventId(const httplib::Request& req) {
    std::string text = req.get_header_value("Last-Event-ID");
    if (text.empty() && req.has_param("lastEventId")) text = req.get_param_value("lastEventId");
    if (text.empty()) return 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (*end || v < 0) throw ApiError(400, "invalid_header", "Last-Event-ID must be a non-negative integer");
    return v;
}

void streamEvents(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = pathId(req, 1, isJobId, "job");
    auto job = ctx.jobs.job(id);
    if (!job || !ctx.caller(req).owns(job->owner)) throw ApiError(404, "not_found", "no such job", {{"id", id}});
    const int64_t after = lastEventId(req);
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    auto last = std::make_shared<int64_t>(after);
    auto idleSince = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    res.set_chunked_content_provider("text/event-stream", [&ctx, id, last, idleSince](size_t, httplib::DataSink& sink) {
        // Terminal is read before the events, so the final state event is never missed.
        auto job = ctx.jobs.job(id);
        const bool finished = !job || job->terminal();
        std::vector<EventRecord> events = ctx.jobs.eventsAfter(id, *last);
        for (const auto& e : events) {
            const std::string text = "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data.dump() + "\n\n";
            if (!sink.write(text.data(), text.size())) return false;
            *last = e.id;
        }
        if (events.empty()) {
            if (finished || ctx.stopping) {
                sink.done();
                return true;
            }
            if (std::chrono::steady_clock::now() - *idleSince > std::chrono::seconds(10)) {
                const std::string ping = ": keep-alive\n\n";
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

}  // namespace

void registerEventRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("GET", "/api/v1/jobs/{id}/events", Scope::kClient,
               [&ctx](const auto& req, auto& res) { streamEvents(ctx, req, res); });
}

}  // namespace pf::server
