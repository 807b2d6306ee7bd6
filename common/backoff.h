// The one back-off policy of whatever waits before trying again (issue 28): the
// worker's last tiles (service/tile_sender.*), `photonfarm submit`'s downloads, the
// typed client's event stream reconnecting (api/client/), and a busy store's statements
// (server/store/busy_retry.*). The delays start at firstMs and grow by factor, plus
// addMs, up to maxMs; the waits are the Clock&'s, so tests move a ManualClock instead
// of sleeping (STYLE.md rule 13).
//   {250, 4000}            250, 500, 1000, 2000, 4000, 4000 ...   (doubling)
//   {250, 5000, 1.0, 250}  250, 500, 750, ... 5000                 (linear)
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

#include "common/clock.h"

namespace pf {

struct BackoffPolicy {
    int64_t firstMs = 250;
    int64_t maxMs = 5000;
    double factor = 2.0;
    int64_t addMs = 0;
};

class Backoff {
public:
    Backoff(const Clock& clock, BackoffPolicy policy) : m_clock(clock), m_policy(policy), m_nextMs(policy.firstMs) {}

    // The delay the next wait() takes (before any cap).
    int64_t nextMs() const { return m_nextMs; }
    // Waits the next delay, at most capMs, on the clock; the delay after grows. Returns
    // the milliseconds waited.
    int64_t wait(int64_t capMs = std::numeric_limits<int64_t>::max()) {
        const int64_t ms = std::max<int64_t>(0, std::min(m_nextMs, capMs));
        m_clock.sleepMs(ms);
        grow();
        ++m_waits;
        return ms;
    }
    // Takes the delay after the next one without waiting (where something else waits,
    // a Retry-After).
    void grow() {
        m_nextMs = std::min(m_policy.maxMs, int64_t(double(m_nextMs) * m_policy.factor) + m_policy.addMs);
    }
    int waits() const { return m_waits; }
    const Clock& clock() const { return m_clock; }

private:
    const Clock& m_clock;
    BackoffPolicy m_policy;
    int64_t m_nextMs;
    int m_waits = 0;
};

}  // namespace pf
