// common/backoff.h on a ManualClock: the delays of each policy its users take, the cap
// of one wait, and that waiting is the clock's (a manual clock moves, nothing sleeps).
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "common/backoff.h"

namespace pf {
namespace {

std::vector<int64_t> waits(BackoffPolicy policy, int n) {
    ManualClock clock(0);
    Backoff b(clock, policy);
    std::vector<int64_t> out;
    for (int i = 0; i < n; ++i) {
        const int64_t before = clock.nowMs();
        const int64_t waited = b.wait();
        EXPECT_EQ(waited, clock.nowMs() - before) << "wait() returns what the clock moved";
        out.push_back(waited);
    }
    EXPECT_EQ(b.waits(), n);
    return out;
}

TEST(Backoff, DoublesUpToItsCeiling) {
    EXPECT_EQ(waits({250, 4000}, 7), (std::vector<int64_t>{250, 500, 1000, 2000, 4000, 4000, 4000}));
    EXPECT_EQ(waits({5, 250}, 8), (std::vector<int64_t>{5, 10, 20, 40, 80, 160, 250, 250})) << "a busy store's";
}

TEST(Backoff, GrowsLinearlyWithAFactorOfOne) {
    EXPECT_EQ(waits({250, 1000, 1.0, 250}, 6), (std::vector<int64_t>{250, 500, 750, 1000, 1000, 1000}))
        << "the event stream's reconnects";
}

TEST(Backoff, ACappedWaitIsShortButTheNextStillGrows) {
    ManualClock clock(0);
    Backoff b(clock, {100, 1000});
    EXPECT_EQ(b.wait(30), 30);
    EXPECT_EQ(clock.nowMs(), 30);
    EXPECT_EQ(b.nextMs(), 200);
    b.grow();  // a wait taken elsewhere (a Retry-After)
    EXPECT_EQ(b.nextMs(), 400);
    EXPECT_EQ(b.wait(-5), 0) << "never a negative wait";
    EXPECT_EQ(clock.nowMs(), 30);
}

TEST(Backoff, ManualTimeDoesNotSleep) {
    ManualClock clock;
    Backoff b(clock, {60'000, 60'000});
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 100; ++i) b.wait();
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1)) << "100 minutes of back-off";
    EXPECT_EQ(clock.nowMs(), ManualClock().nowMs() + 100 * 60'000);
}

}  // namespace
}  // namespace pf
