#include "store/busy_retry.h"

#include <sqlite3.h>

#include "common/backoff.h"

namespace pf::server {

bool BusyRetry::isBusy(int code) {
    const int primary = code & 0xff;
    return primary == SQLITE_BUSY || primary == SQLITE_LOCKED;
}

int BusyRetry::run(const std::function<int()>& attempt) {
    const int64_t start = m_clock.nowMs();
    Backoff backoff(m_clock, {5, 250});
    while (true) {
        const int rc = attempt();
        if (!isBusy(rc)) return rc;
        const int64_t waited = m_clock.nowMs() - start;
        if (waited >= m_policy.maxWaitMs) {
            ++m_exhausted;
            return rc;
        }
        const int64_t before = m_clock.nowMs();
        backoff.wait(m_policy.maxWaitMs - waited);
        m_waitedUs += uint64_t(std::max<int64_t>(0, m_clock.nowMs() - before) * 1000);
        ++m_retries;
    }
}

BusyRetry::Stats BusyRetry::stats() const {
    return {m_retries.load(), m_exhausted.load(), double(m_waitedUs.load()) / 1e6};
}

}  // namespace pf::server
