// handlers/lease_rate_limit.h on a ManualClock: one upload per lease per interval, the
// refusal a 429 with Retry-After rounded up to whole seconds and the wait in ms, each
// lease on its own, and a forgotten lease admitted at once.
#include <gtest/gtest.h>

#include "handlers/api_error.h"
#include "handlers/lease_rate_limit.h"

namespace pf::server {
namespace {

// The refusal's "status code retryAfterMs Retry-After", or "admitted".
std::string admit(LeaseRateLimit& limit, const std::string& lease, int64_t intervalMs) {
    httplib::Response res;
    try {
        limit.admit(lease, intervalMs, res);
    } catch (const ApiError& e) {
        return std::to_string(e.status()) + " " + std::string(api::toString(e.code())) + " " +
               e.details()["retryAfterMs"].dump() + " " + res.get_header_value("Retry-After");
    }
    return "admitted";
}

TEST(LeaseRateLimit, OneUploadPerLeasePerIntervalOnTheClock) {
    ManualClock clock;
    LeaseRateLimit limit(clock, api::ErrorCode::kTooManyTiles, "tile uploads");
    EXPECT_EQ(admit(limit, "a", 400), "admitted");
    EXPECT_EQ(admit(limit, "b", 400), "admitted") << "each lease on its own";
    clock.advanceMs(150);
    EXPECT_EQ(admit(limit, "a", 400), "429 too_many_tiles 250 1");
    clock.advanceMs(249);
    EXPECT_EQ(admit(limit, "a", 400), "429 too_many_tiles 1 1");
    clock.advanceMs(1);
    EXPECT_EQ(admit(limit, "a", 400), "admitted") << "the interval has passed";
    EXPECT_EQ(admit(limit, "a", 2500), "429 too_many_tiles 2500 3") << "Retry-After rounds up";
    limit.forget("a");
    EXPECT_EQ(admit(limit, "a", 2500), "admitted");
}

}  // namespace
}  // namespace pf::server
