#include "store/busy_retry.h"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace pf::server {

bool BusyRetry::isBusy(int code) {
    const int primary = code & 0xff;
    return primary == SQLITE_BUSY || primary == SQLITE_LOCKED;
}

int BusyRetry::run(const std::function<int()>& attempt) {
    using namespace std::chrono;
    const auto start = steady_clock::now();
    int delayMs = 5;
    while (true) {
        const int rc = attempt();
        if (!isBusy(rc)) return rc;
        const auto waited = duration_cast<milliseconds>(steady_clock::now() - start).count();
        if (waited >= m_policy.maxWaitMs) {
            ++m_exhausted;
            return rc;
        }
        const int sleepMs = int(std::min<int64_t>(delayMs, m_policy.maxWaitMs - waited));
        const auto before = steady_clock::now();
        std::this_thread::sleep_for(milliseconds(sleepMs));
        m_waitedUs += uint64_t(duration_cast<microseconds>(steady_clock::now() - before).count());
        ++m_retries;
        delayMs = std::min(delayMs * 2, 250);
    }
}

BusyRetry::Stats BusyRetry::stats() const {
    return {m_retries.load(), m_exhausted.load(), double(m_waitedUs.load()) / 1e6};
}

}  // namespace pf::server
