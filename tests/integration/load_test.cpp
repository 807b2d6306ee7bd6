// A bounded load test against the real server process, no worker: 32 clients following
// a job's events (server-sent events) stay connected while 16 threads submit 400 jobs
// and read them back and list them; then every followed job is cancelled and each
// client must see its "cancelled" event. Latency percentiles per request kind are
// printed (not asserted: speed is measured, never asserted); errors must be zero.
#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>

#include "service_harness.h"

namespace pf::test {
namespace {

const std::string kToken = "load-client-tok";

class Latencies {
public:
    void add(const std::string& kind, std::chrono::steady_clock::duration d) {
        std::lock_guard lock(m_mutex);
        m_ms[kind].push_back(std::chrono::duration<double, std::milli>(d).count());
    }
    void print() {
        std::lock_guard lock(m_mutex);
        std::printf("[ load ] %-22s %6s %9s %9s %9s %9s\n", "request", "n", "p50 ms", "p95 ms", "p99 ms", "max ms");
        for (auto& [kind, v] : m_ms) {
            std::sort(v.begin(), v.end());
            auto at = [&](double q) { return v[std::min(v.size() - 1, size_t(q * double(v.size())))]; };
            std::printf("[ load ] %-22s %6zu %9.2f %9.2f %9.2f %9.2f\n", kind.c_str(), v.size(), at(0.50), at(0.95),
                        at(0.99), v.back());
        }
    }

private:
    std::mutex m_mutex;
    std::map<std::string, std::vector<double>> m_ms;
};

TEST(Load, HundredsOfSubmissionsAndDozensOfEventStreamsWithoutAnError) {
    auto dir = scratchDir("load");
    // Every connection comes from 127.0.0.1 here, so the per-peer cap is off (as behind
    // an ingress); threads cover the held event streams and the submitters.
    auto server = startServer(dir, {"--client-token", kToken, "--threads", "64", "--max-connections-per-peer", "0"});
    auto c = client(server.url, kToken);
    const std::string scene = uploadGlb(*c, "cornell_box.glb");
    Latencies latencies;
    std::atomic<int> errors{0};
    auto timed = [&](const std::string& kind, auto&& call, int expected) {
        const auto t0 = std::chrono::steady_clock::now();
        httplib::Result r = call();
        latencies.add(kind, std::chrono::steady_clock::now() - t0);
        if (!r || r->status != expected) {
            ++errors;
            std::printf("[ load ] %s: %s\n", kind.c_str(), statusAndCode(r).c_str());
        }
        return r;
    };

    // The followed jobs and their event streams.
    const int kStreams = 32;
    std::vector<std::string> followed;
    for (int i = 0; i < kStreams; ++i) followed.push_back(submit(*c, scene, tinySettings(10)));
    std::atomic<int> connected{0}, sawCancel{0};
    std::vector<std::chrono::steady_clock::time_point> cancelSent(kStreams);
    std::vector<std::thread> streams;
    for (int i = 0; i < kStreams; ++i)
        streams.emplace_back([&, i] {
            auto sse = client(server.url, kToken);
            sse->set_read_timeout(60, 0);
            std::string buffer;
            bool first = true;
            const auto t0 = std::chrono::steady_clock::now();
            auto r =
                sse->Get(("/api/v1/jobs/" + followed[size_t(i)] + "/events").c_str(), [&](const char* d, size_t n) {
                    if (first) {
                        latencies.add("events first byte", std::chrono::steady_clock::now() - t0);
                        ++connected;
                        first = false;
                    }
                    buffer.append(d, n);
                    if (buffer.find("\"state\":\"cancelled\"") != std::string::npos) {
                        latencies.add("events cancel seen", std::chrono::steady_clock::now() - cancelSent[size_t(i)]);
                        ++sawCancel;
                    }
                    return true;
                });
            if (!r || r->status != 200) ++errors;
        });
    ASSERT_TRUE(waitFor([&] { return connected == kStreams; }, 20s)) << connected;

    // The submitters: 16 threads x 25 jobs, each read back, and a listing every 5.
    const int kThreads = 16, kPerThread = 25;
    std::vector<std::thread> submitters;
    const auto t0 = std::chrono::steady_clock::now();
    for (int t = 0; t < kThreads; ++t)
        submitters.emplace_back([&, t] {
            auto http = client(server.url, kToken);
            for (int i = 0; i < kPerThread; ++i) {
                const httplib::Headers key = {
                    {"Idempotency-Key", "load-" + std::to_string(t) + "-" + std::to_string(i)}};
                auto r = timed("POST /jobs", [&] { return postJob(*http, scene, tinySettings(4), key); }, 201);
                const std::string id = r ? body(r).value("id", "") : "";
                timed("GET /jobs/{id}", [&] { return http->Get(("/api/v1/jobs/" + id).c_str()); }, 200);
                if (i % 5 == 0) timed("GET /jobs?limit=100", [&] { return http->Get("/api/v1/jobs?limit=100"); }, 200);
            }
        });
    for (auto& t : submitters) t.join();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    for (int i = 0; i < kStreams; ++i) {
        cancelSent[size_t(i)] = std::chrono::steady_clock::now();
        timed(
            "POST /jobs/{id}/cancel",
            [&] {
                return c->Post(("/api/v1/jobs/" + followed[size_t(i)] + "/cancel").c_str(), "", "application/json");
            },
            200);
    }
    for (auto& t : streams) t.join();
    latencies.print();
    std::printf("[ load ] %d submissions from %d threads in %.2f s (%.0f/s) with %d event streams open\n",
                kThreads * kPerThread, kThreads, seconds, kThreads * kPerThread / seconds, kStreams);
    EXPECT_EQ(errors, 0);
    EXPECT_EQ(sawCancel, kStreams);
    EXPECT_EQ(body(c->Get("/api/v1/jobs?state=queued&limit=1"))["jobs"].size(), 1u);
}

}  // namespace
}  // namespace pf::test
