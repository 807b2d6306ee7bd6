// Liveness, readiness and Prometheus metrics (api/openapi.yaml: Health). Open to all:
// they reveal counts and worker ids and names, never job contents.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>

#include "api/events.h"
#include "handlers/api_error.h"
#include "router.h"

namespace pf::server {
namespace {

// A label value in the text format: backslash, quote and newline escaped.
std::string labelValue(const std::string& v) {
    std::string out;
    for (char c : v) {
        if (c == '\\' || c == '"') out += '\\';
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        out += c;
    }
    return out;
}

// A sample value: integers as integers, the rest with enough digits to round-trip.
std::string number(double v) {
    if (std::abs(v) < 1e15 && v == double(int64_t(v))) return std::to_string(int64_t(v));  // NaN fails the first
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

// Leases and workers as a farm operator graphs them: how old the active leases are
// (and how long since each was heard from: a lost host shows here before its lease
// expires), workers busy / idle / stale by when they last called, pass times, and
// each worker's photon rate.
void farmMetrics(Context& ctx, std::string& out,
                 const std::function<void(const std::string&, const std::string&, const std::string&)>& help) {
    const int64_t now = ctx.clock.nowMs();
    const std::vector<LeaseRecord> leases = ctx.jobs.activeLeaseList();
    double oldest = 0, sumAge = 0, silentLongest = 0;
    std::set<std::string> busy;
    for (const LeaseRecord& l : leases) {
        const double age = double(std::max<int64_t>(now - l.createdMs, 0)) / 1000.0;
        const double silent = double(std::max<int64_t>(now - (l.expiresMs - ctx.config.leaseMs), 0)) / 1000.0;
        oldest = std::max(oldest, age);
        silentLongest = std::max(silentLongest, silent);
        sumAge += age;
        busy.insert(l.workerId);
    }
    help("photonfarm_lease_age_oldest_seconds", "Age of the oldest active lease (0 without leases).", "gauge");
    out += "photonfarm_lease_age_oldest_seconds " + number(oldest) + "\n";
    help("photonfarm_lease_age_mean_seconds", "Mean age of the active leases (0 without leases).", "gauge");
    out += "photonfarm_lease_age_mean_seconds " + number(leases.empty() ? 0 : sumAge / double(leases.size())) + "\n";
    help("photonfarm_lease_heartbeat_age_oldest_seconds",
         "Longest time since an active lease's last heartbeat; near the lease time means a worker is lost.", "gauge");
    out += "photonfarm_lease_heartbeat_age_oldest_seconds " + number(silentLongest) + "\n";
    help("photonfarm_lease_seconds", "The lease time: a lease expires this long after its last heartbeat.", "gauge");
    out += "photonfarm_lease_seconds " + number(double(ctx.config.leaseMs) / 1000.0) + "\n";

    const std::vector<FarmMetrics::Worker> workers = ctx.farm.workers(now);
    std::map<std::string, int> byState = {{"busy", 0}, {"idle", 0}, {"stale", 0}};
    std::string rates, passes;
    for (const FarmMetrics::Worker& w : workers) {
        const bool fresh = now - w.lastSeenMs <= ctx.config.leaseMs;
        ++byState[!fresh ? "stale" : busy.count(w.id) ? "busy" : "idle"];
        if (!fresh) continue;  // a stale worker's last rate is not its rate now
        auto record = ctx.catalog.worker(w.id);
        const std::string labels =
            "{worker=\"" + labelValue(w.id) + "\",name=\"" + labelValue(record ? record->name : "") + "\"}";
        if (w.photonsPerSecond)
            rates += "photonfarm_worker_photons_per_second" + labels + " " + number(*w.photonsPerSecond) + "\n";
        if (w.lastPassSeconds)
            passes += "photonfarm_worker_pass_seconds" + labels + " " + number(*w.lastPassSeconds) + "\n";
    }
    help("photonfarm_workers", "Workers this server has heard from in the last hour, by state: busy (holds a lease) "
         "and idle were seen within the lease time, stale were not.", "gauge");
    for (const auto& [state, n] : byState)
        out += "photonfarm_workers{state=\"" + state + "\"} " + std::to_string(n) + "\n";
    help("photonfarm_worker_photons_per_second",
         "Photons traced per second in the worker's last pass that traced photons.", "gauge");
    out += rates;
    help("photonfarm_worker_pass_seconds", "Wall time of the worker's last pass.", "gauge");
    out += passes;

    // The series' names spelt out whole: deploy/validate greps this file for them.
    const std::string bucket = "photonfarm_pass_duration_seconds_bucket", sum = "photonfarm_pass_duration_seconds_sum",
                      count = "photonfarm_pass_duration_seconds_count";
    const FarmMetrics::Histogram h = ctx.farm.passSeconds();
    help("photonfarm_pass_duration_seconds", "Wall time of one progressive pass, as reported by the workers.",
         "histogram");
    for (size_t i = 0; i < FarmMetrics::kPassBuckets.size(); ++i)
        out += bucket + "{le=\"" + number(FarmMetrics::kPassBuckets[i]) + "\"} " + std::to_string(h.cumulative[i]) +
               "\n";
    out += bucket + "{le=\"+Inf\"} " + std::to_string(h.count) + "\n";
    out += sum + " " + number(h.sum) + "\n";
    out += count + " " + std::to_string(h.count) + "\n";
}

std::string metrics(Context& ctx) {
    std::string out;
    auto gauge = [&out](const std::string& name, const std::string& help, const std::string& type) {
        out += "# HELP " + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
    };
    const auto counts = ctx.jobs.countByState();
    gauge("photonfarm_queue_depth", "Jobs waiting for a worker.", "gauge");
    out += "photonfarm_queue_depth " + std::to_string(counts.at(JobState::kQueued)) + "\n";
    gauge("photonfarm_jobs", "Jobs by state.", "gauge");
    // By wire name, in the name order the metric has always had.
    const nlohmann::json byName = api::jobStateCounts(counts);
    for (const auto& [state, n] : byName.items())
        out += "photonfarm_jobs{state=\"" + state + "\"} " + std::to_string(n.get<int>()) + "\n";
    gauge("photonfarm_leases_active", "Leases held by workers now.", "gauge");
    out += "photonfarm_leases_active " + std::to_string(ctx.jobs.activeLeases()) + "\n";
    gauge("photonfarm_workers_registered", "Workers that have registered.", "gauge");
    out += "photonfarm_workers_registered " + std::to_string(ctx.catalog.workerCount()) + "\n";
    gauge("photonfarm_http_requests_total", "HTTP requests routed to a handler.", "counter");
    out += "photonfarm_http_requests_total " + std::to_string(ctx.requests.load()) + "\n";
    gauge("photonfarm_upload_bytes_total", "Bytes accepted in uploads.", "counter");
    out += "photonfarm_upload_bytes_total " + std::to_string(ctx.uploadBytes.load()) + "\n";
    const BusyRetry::Stats busy = ctx.db.busyStats();
    gauge("photonfarm_store_busy_retries_total",
          "Store statements run again because another connection held SQLite's lock.", "counter");
    out += "photonfarm_store_busy_retries_total " + std::to_string(busy.retries) + "\n";
    gauge("photonfarm_store_busy_wait_seconds_total", "Time spent backing off a busy store.", "counter");
    out += "photonfarm_store_busy_wait_seconds_total " + number(busy.waitedSeconds) + "\n";
    gauge("photonfarm_store_busy_exhausted_total",
          "Store statements given up on after every retry (the request got 503 store_busy).", "counter");
    out += "photonfarm_store_busy_exhausted_total " + std::to_string(busy.exhausted) + "\n";
    gauge("photonfarm_store_unwritable_total",
          "Requests answered 507: the data directory was full, failing or read-only.", "counter");
    out += "photonfarm_store_unwritable_total " + std::to_string(ctx.unwritableAnswers.load()) + "\n";
    farmMetrics(ctx, out, gauge);
    return out;
}

}  // namespace

void registerHealthRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("GET", "/healthz", Scope::kPublic,
               [](const auto&, auto& res) { sendJson(res, 200, {{"status", "ok"}}); });
    router.add("GET", "/readyz", Scope::kPublic, [&ctx](const auto&, auto& res) {
        if (ctx.stopping) throw ApiError(503, ErrorCode::kShuttingDown, "the server is shutting down");
        ctx.jobs.countByState();  // the store answers
        sendJson(res, 200, {{"status", "ready"}});
    });
    router.add("GET", "/metrics", Scope::kPublic, [&ctx](const auto&, auto& res) {
        res.set_content(metrics(ctx), "text/plain; version=0.0.4");
    });
}

}  // namespace pf::server
