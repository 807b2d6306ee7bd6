#include "farm_metrics.h"

#include <algorithm>

namespace pf::server {

void FarmMetrics::sawWorker(const std::string& workerId, int64_t nowMs) {
    std::lock_guard lock(m_mutex);
    Worker& w = m_workers[workerId];
    w.id = workerId;
    w.lastSeenMs = std::max(w.lastSeenMs, nowMs);
}

void FarmMetrics::recordPass(const std::string& workerId, double passSeconds, std::optional<double> photonsPerSecond,
                             int64_t nowMs) {
    std::lock_guard lock(m_mutex);
    Worker& w = m_workers[workerId];
    w.id = workerId;
    w.lastSeenMs = std::max(w.lastSeenMs, nowMs);
    w.lastPassSeconds = passSeconds;
    // A pass that read an earlier photon map (several eye samples a map) reports no
    // rate: the gauge keeps the last photon pass's.
    if (photonsPerSecond) w.photonsPerSecond = photonsPerSecond;
    for (size_t i = 0; i < kPassBuckets.size(); ++i)
        if (passSeconds <= kPassBuckets[i]) ++m_passes.cumulative[i];
    ++m_passes.count;
    m_passes.sum += passSeconds;
}

std::vector<FarmMetrics::Worker> FarmMetrics::workers(int64_t nowMs) {
    std::lock_guard lock(m_mutex);
    std::vector<Worker> out;
    for (auto it = m_workers.begin(); it != m_workers.end();) {
        if (nowMs - it->second.lastSeenMs > kForgetMs) {
            it = m_workers.erase(it);
            continue;
        }
        out.push_back(it->second);
        ++it;
    }
    return out;
}

FarmMetrics::Histogram FarmMetrics::passSeconds() const {
    std::lock_guard lock(m_mutex);
    return m_passes;
}

}  // namespace pf::server
