// At most one upload of a kind (previews, tiles) per lease every interval: a faster one
// is answered 429 with Retry-After, and the worker sends its newest state later
// instead of a backlog. Thread-safe; forgets leases that ended (forget) or, past a
// bound, all of them (a forgotten lease at worst gets one upload early).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include <httplib.h>

#include "api/error_code.h"
#include "common/clock.h"

namespace pf::server {

class LeaseRateLimit {
public:
    // code and what name the refusal: (kTooManyTiles, "tile uploads").
    // clock: the server's (tests move a ManualClock past the interval).
    LeaseRateLimit(const Clock& clock, api::ErrorCode code, const char* what)
        : m_clock(clock), m_code(code), m_what(what) {}

    // Admits the upload, or throws ApiError 429 (Retry-After set on res).
    void admit(const std::string& leaseId, int64_t intervalMs, httplib::Response& res);
    void forget(const std::string& leaseId);

private:
    const Clock& m_clock;
    api::ErrorCode m_code;
    const char* m_what;
    std::mutex m_mutex;
    std::map<std::string, int64_t> m_lastMs;  // per lease, on m_clock
};

}  // namespace pf::server
