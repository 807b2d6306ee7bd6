// A busy store waited out (issue 16). SQLite answers SQLITE_BUSY or SQLITE_LOCKED when
// another connection (a backup, an operator's sqlite3 shell, a second server pointed at
// the same directory by mistake) holds the lock for longer than the connection's own
// short busy timeout. The statement, BEGIN or COMMIT that got it has changed nothing, so
// it is run again after a back-off (5 ms doubling to 250 ms, common/backoff.h, on the
// Clock& it is given) until it succeeds or maxWaitMs have passed; then the caller sees a
// StoreError whose busy() is true, which
// the routes answer with 503 store_busy and Retry-After. Nothing is retried above one
// statement: a transaction that fails is rolled back whole, so a wait delays an answer
// but never makes a second lease or loses an event. What the waits cost is counted for
// /metrics.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "common/clock.h"

namespace pf::server {

class BusyRetry {
public:
    struct Policy {
        int sqliteTimeoutMs = 50;  // SQLite's own busy handler, per attempt
        int maxWaitMs = 5000;      // back-off in all before giving up
    };
    explicit BusyRetry(Policy policy, const Clock& clock = steadyClock()) : m_policy(policy), m_clock(clock) {}

    // Runs attempt (which returns an SQLite result code) again while that code is
    // busy or locked and the wait is not spent; returns the last code.
    int run(const std::function<int()>& attempt);
    const Policy& policy() const { return m_policy; }

    struct Stats {
        uint64_t retries = 0;     // attempts run again after a busy answer
        uint64_t exhausted = 0;   // statements given up on (the caller saw busy)
        double waitedSeconds = 0; // time spent backing off (on the clock)
    };
    Stats stats() const;

    // SQLITE_BUSY or SQLITE_LOCKED, any extended code of them.
    static bool isBusy(int sqliteCode);

private:
    Policy m_policy;
    const Clock& m_clock;
    std::atomic<uint64_t> m_retries{0}, m_exhausted{0}, m_waitedUs{0};
};

}  // namespace pf::server
