#include "handlers/lease_rate_limit.h"

#include "handlers/api_error.h"

namespace pf::server {

void LeaseRateLimit::admit(const std::string& leaseId, int64_t intervalMs, httplib::Response& res) {
    const int64_t now = m_clock.nowMs();
    std::lock_guard lock(m_mutex);
    auto it = m_lastMs.find(leaseId);
    if (it != m_lastMs.end() && now - it->second < intervalMs) {
        const int64_t waitMs = intervalMs - (now - it->second);
        res.set_header("Retry-After", std::to_string((waitMs + 999) / 1000));
        throw ApiError(429, m_code,
                       std::string(m_what) + " from one lease are limited to one per " + std::to_string(intervalMs) +
                           " ms",
                       {{"retryAfterMs", waitMs}});
    }
    if (m_lastMs.size() > 4096) m_lastMs.clear();  // leases long gone
    m_lastMs[leaseId] = now;
}

void LeaseRateLimit::forget(const std::string& leaseId) {
    std::lock_guard lock(m_mutex);
    m_lastMs.erase(leaseId);
}

}  // namespace pf::server
