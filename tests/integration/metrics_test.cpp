// The operator's metrics against a real server (in-process, real SQLite) and a real
// worker process: /metrics is valid Prometheus text, and while a job renders it shows
// the lease's age, the worker busy, its pass times and photon rate; after the worker
// is gone it shows it stale.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server.h"
#include "support/child_process.h"
#include "support/test_paths.h"
#include "support/worker_process.h"

namespace pf::server {
namespace {

using namespace std::chrono_literals;
using test::readText;
using test::waitFor;
const std::string kClientToken = "client-secret", kWorkerToken = "worker-secret";

// One sample: name, labels, value.
struct Sample {
    std::string name;
    std::map<std::string, std::string> labels;
    double value = 0;
};

// Parses the Prometheus text format strictly enough to catch what a scraper rejects:
// every sample's family has one TYPE line before it, names and labels are well
// formed, label values are escaped, values are numbers, and histograms have
// increasing buckets ending in +Inf equal to _count.
std::vector<Sample> parseExposition(const std::string& text) {
    static const std::regex sampleLine(R"(^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{(.*)\})? (\S+)$)");
    static const std::regex label(R"(([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\]|\\["\\n])*)\"(,|$))");
    static const std::regex typeLine(
        R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) (counter|gauge|histogram|summary|untyped)$)");
    std::map<std::string, std::string> types;
    std::vector<Sample> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::smatch m;
        if (line.rfind("# TYPE ", 0) == 0) {
            EXPECT_TRUE(std::regex_match(line, m, typeLine)) << line;
            EXPECT_FALSE(types.count(m[1])) << "two TYPE lines for " << m[1];
            types[m[1]] = m[2];
            continue;
        }
        if (line.rfind("# HELP ", 0) == 0) continue;
        EXPECT_FALSE(line.empty() || line[0] == '#') << "stray line: " << line;
        if (!std::regex_match(line, m, sampleLine)) {
            ADD_FAILURE() << "not a sample: " << line;
            continue;
        }
        Sample s{m[1], {}, 0};
        std::string labels = m[3];
        for (std::smatch l; !labels.empty() && std::regex_search(labels, l, label) && l.position(0) == 0;
             labels = l.suffix())
            s.labels[l[1]] = l[2];
        EXPECT_TRUE(labels.empty()) << "bad labels in " << line;
        const std::string value = m[4];
        size_t used = 0;
        s.value = value == "+Inf" ? INFINITY : std::stod(value, &used);
        EXPECT_TRUE(value == "+Inf" || used == value.size()) << line;
        std::string family = s.name;
        for (const char* suffix : {"_bucket", "_sum", "_count"})
            if (!types.count(family) && family.size() > strlen(suffix) &&
                family.compare(family.size() - strlen(suffix), std::string::npos, suffix) == 0)
                family = family.substr(0, family.size() - strlen(suffix));
        EXPECT_TRUE(types.count(family)) << "no TYPE before " << s.name;
        out.push_back(s);
    }
    // Histograms: cumulative buckets, +Inf last and equal to _count.
    for (const auto& [family, type] : types) {
        if (type != "histogram") continue;
        double previous = 0, inf = -1, count = -1;
        for (const Sample& s : out) {
            if (s.name == family + "_bucket") {
                EXPECT_GE(s.value, previous) << family << " le=" << s.labels.at("le");
                previous = s.value;
                if (s.labels.at("le") == "+Inf") inf = s.value;
            }
            if (s.name == family + "_count") count = s.value;
        }
        EXPECT_EQ(inf, count) << family;
    }
    return out;
}

std::vector<Sample> scrape(httplib::Client& c) {
    auto r = c.Get("/metrics");
    EXPECT_TRUE(r && r->status == 200);
    if (!r) return {};
    EXPECT_EQ(r->get_header_value("Content-Type").rfind("text/plain", 0), 0u);
    return parseExposition(r->body);
}

std::optional<double> value(const std::vector<Sample>& samples, const std::string& name,
                            const std::map<std::string, std::string>& labels = {}) {
    for (const Sample& s : samples) {
        if (s.name != name) continue;
        bool match = true;
        for (const auto& [k, v] : labels) match = match && s.labels.count(k) && s.labels.at(k) == v;
        if (match) return s.value;
    }
    return std::nullopt;
}

TEST(Metrics, LeaseAgeWorkersPassTimesAndPhotonRatesFromARealWorker) {
    auto dir = test::scratchDir("metrics_farm");
    ServerConfig config;
    config.dataDir = dir / "data";
    config.port = 0;
    config.clientTokens = {{"default", kClientToken}};
    config.workerTokens = {{"default", kWorkerToken}};
    config.leaseMs = 2000;
    config.sweepIntervalMs = 100;
    config.threads = 8;
    SystemClock clock;
    Server server(config, clock);
    server.start();
    httplib::Client c(server.url());
    c.set_bearer_token_auth(kClientToken.c_str());
    c.set_read_timeout(30, 0);

    // Before any worker: every family present, at zero.
    auto empty = scrape(c);
    EXPECT_EQ(value(empty, "photonfarm_lease_age_oldest_seconds"), 0.0);
    EXPECT_EQ(value(empty, "photonfarm_workers", {{"state", "busy"}}), 0.0);
    EXPECT_EQ(value(empty, "photonfarm_pass_duration_seconds_count"), 0.0);
    EXPECT_EQ(value(empty, "photonfarm_lease_seconds"), 2.0);

    auto scene = c.Post("/api/v1/scenes", readText(test::scenePath("cornell_box.glb")), "model/gltf-binary");
    ASSERT_TRUE(scene && scene->status == 201);
    const nlohmann::json body = {{"scene", nlohmann::json::parse(scene->body)["id"]},
                                 {"settings", {{"width", 32}, {"height", 24}, {"passes", 100000}, {"photons", 2000}}}};
    auto job = c.Post("/api/v1/jobs", body.dump(), "application/json");
    ASSERT_TRUE(job && job->status == 201);
    const std::string jobId = nlohmann::json::parse(job->body)["id"];
    test::WorkerProcess worker(server.url(), dir, "metrics \"worker\"", kWorkerToken,
                               {"--preview-every", "0.5", "--log-format", "json"});

    // While it renders: busy, a lease older than a pass, passes timed, photons counted.
    std::vector<Sample> busy;
    ASSERT_TRUE(waitFor(
        [&] {
            busy = scrape(c);
            return value(busy, "photonfarm_pass_duration_seconds_count").value_or(0) >= 3 &&
                   value(busy, "photonfarm_lease_age_oldest_seconds").value_or(0) > 0.2;
        },
        90s))
        << worker.log();
    EXPECT_EQ(value(busy, "photonfarm_workers", {{"state", "busy"}}), 1.0);
    EXPECT_EQ(value(busy, "photonfarm_workers", {{"state", "stale"}}), 0.0);
    EXPECT_EQ(value(busy, "photonfarm_leases_active"), 1.0);
    const double oldest = *value(busy, "photonfarm_lease_age_oldest_seconds");
    EXPECT_EQ(value(busy, "photonfarm_lease_age_mean_seconds"), oldest) << "one lease: mean = oldest";
    EXPECT_LT(oldest, 120);
    EXPECT_LE(*value(busy, "photonfarm_lease_heartbeat_age_oldest_seconds"), 2.0) << "heartbeats keep it fresh";
    const double count = *value(busy, "photonfarm_pass_duration_seconds_count");
    const double sum = *value(busy, "photonfarm_pass_duration_seconds_sum");
    EXPECT_GT(sum, 0);
    EXPECT_LT(sum / count, 30) << "a 32x24 pass takes well under 30 s";
    // The worker's own gauges, labelled with its id and (escaped) name.
    std::string workerId;
    for (const Sample& s : busy)
        if (s.name == "photonfarm_worker_photons_per_second") {
            workerId = s.labels.at("worker");
            EXPECT_EQ(s.labels.at("name"), "metrics \\\"worker\\\"");
            // 2000 photons (plus caustic photons for mirrors/glass: none here) per pass.
            EXPECT_GT(s.value, 2000 / 30.0);
            EXPECT_LT(s.value, 2000 / 1e-4);
        }
    ASSERT_FALSE(workerId.empty()) << "no photonfarm_worker_photons_per_second sample";
    const double lastPass = *value(busy, "photonfarm_worker_pass_seconds", {{"worker", workerId}});
    EXPECT_GT(lastPass, 0);
    EXPECT_LE(*value(busy, "photonfarm_pass_duration_seconds_bucket", {{"le", "+Inf"}}), count);

    // Cancelled and the worker stopped: idle while it long-polls, then stale once gone.
    ASSERT_EQ(c.Post(("/api/v1/jobs/" + jobId + "/cancel").c_str(), "", "application/json")->status, 200);
    EXPECT_TRUE(waitFor([&] { return value(scrape(c), "photonfarm_workers", {{"state", "idle"}}) == 1.0; }, 20s))
        << worker.log();
    EXPECT_EQ(value(scrape(c), "photonfarm_lease_age_oldest_seconds"), 0.0);
    worker.stop();
    std::vector<Sample> after;
    EXPECT_TRUE(waitFor(
        [&] {
            after = scrape(c);
            return value(after, "photonfarm_workers", {{"state", "stale"}}) == 1.0;
        },
        10s));
    EXPECT_FALSE(value(after, "photonfarm_worker_photons_per_second", {{"worker", workerId}}))
        << "a stale worker's rate is not reported as current";
    EXPECT_GE(value(after, "photonfarm_pass_duration_seconds_count").value_or(0), count);
    // The worker's log was JSON lines all through, with the job's id as a field.
    std::istringstream lines(worker.log());
    int withJob = 0;
    for (std::string line; std::getline(lines, line);) {
        const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        ASSERT_TRUE(j.is_object()) << line;
        withJob += j.value("job", "") == jobId;
    }
    EXPECT_GE(withJob, 2) << worker.log();
}

}  // namespace
}  // namespace pf::server
