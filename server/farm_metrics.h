// What the server observes of its workers, for /metrics (handlers/health.cpp): when
// each worker last called (a heartbeat, a lease request, or each beat of its long
// poll), its last pass time and photon rate from its heartbeats, and a histogram of
// all pass times. In memory only: a restarted server starts empty and fills again as
// workers call, which is what an operator wants of "seen" anyway.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace pf::server {

class FarmMetrics {
public:
    // Upper bounds (seconds) of the pass-time histogram's buckets, +Inf implied.
    static constexpr std::array<double, 13> kPassBuckets = {0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5,
                                                            1,     2.5,  5,     10,   30,  60};
    // A worker silent this long is forgotten (it does not stay "stale" for ever).
    static constexpr int64_t kForgetMs = 3'600'000;

    struct Worker {
        std::string id;
        int64_t lastSeenMs = 0;
        std::optional<double> lastPassSeconds, photonsPerSecond;
    };
    struct Histogram {
        std::array<uint64_t, kPassBuckets.size()> cumulative{};  // observations <= each bound
        uint64_t count = 0;
        double sum = 0;
    };

    void sawWorker(const std::string& workerId, int64_t nowMs);
    // A heartbeat's report of the pass it just finished.
    void recordPass(const std::string& workerId, double passSeconds, std::optional<double> photonsPerSecond,
                    int64_t nowMs);

    std::vector<Worker> workers(int64_t nowMs);  // seen within kForgetMs, by id
    Histogram passSeconds() const;

private:
    mutable std::mutex m_mutex;
    std::map<std::string, Worker> m_workers;
    Histogram m_passes;
};

}  // namespace pf::server
