// Liveness, readiness and Prometheus metrics (api/openapi.yaml: Health). Open to all:
// they reveal counts, never job contents.
#include "handlers/api_error.h"
#include "router.h"

namespace pf::server {
namespace {

std::string metrics(Context& ctx) {
    std::string out;
    auto gauge = [&out](const std::string& name, const std::string& help, const std::string& type) {
        out += "# HELP " + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
    };
    const auto counts = ctx.jobs.countByState();
    gauge("photonfarm_queue_depth", "Jobs waiting for a worker.", "gauge");
    out += "photonfarm_queue_depth " + std::to_string(counts.at("queued")) + "\n";
    gauge("photonfarm_jobs", "Jobs by state.", "gauge");
    for (const auto& [state, n] : counts) out += "photonfarm_jobs{state=\"" + state + "\"} " + std::to_string(n) + "\n";
    gauge("photonfarm_leases_active", "Leases held by workers now.", "gauge");
    out += "photonfarm_leases_active " + std::to_string(ctx.jobs.activeLeases()) + "\n";
    gauge("photonfarm_workers_registered", "Workers that have registered.", "gauge");
    out += "photonfarm_workers_registered " + std::to_string(ctx.catalog.workerCount()) + "\n";
    gauge("photonfarm_http_requests_total", "HTTP requests routed to a handler.", "counter");
    out += "photonfarm_http_requests_total " + std::to_string(ctx.requests.load()) + "\n";
    gauge("photonfarm_upload_bytes_total", "Bytes accepted in uploads.", "counter");
    out += "photonfarm_upload_bytes_total " + std::to_string(ctx.uploadBytes.load()) + "\n";
    return out;
}

}  // namespace

void registerHealthRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("GET", "/healthz", Scope::kPublic,
               [](const auto&, auto& res) { sendJson(res, 200, {{"status", "ok"}}); });
    router.add("GET", "/readyz", Scope::kPublic, [&ctx](const auto&, auto& res) {
        if (ctx.stopping) throw ApiError(503, "stopping", "the server is shutting down");
        ctx.jobs.countByState();  // the store answers
        sendJson(res, 200, {{"status", "ready"}});
    });
    router.add("GET", "/metrics", Scope::kPublic, [&ctx](const auto&, auto& res) {
        res.set_content(metrics(ctx), "text/plain; version=0.0.4");
    });
}

}  // namespace pf::server
