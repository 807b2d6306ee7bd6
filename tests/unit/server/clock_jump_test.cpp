// Issue 16, item 5: a server whose system clock is set back or forward an hour neither
// expires every lease nor keeps a dead worker's lease alive. The server's clock is a
// SteadyWallClock (common/clock.h); here its wall and steady clocks are injected, and
// the job state machine runs on a real SQLite file.
#include <gtest/gtest.h>

#include "common/clock.h"
#include "job_state_machine.h"
#include "store/catalog.h"
#include "store/database.h"
#include "support/job_store.h"

namespace pf::server {
namespace {

constexpr int64_t kHourMs = 3'600'000;
constexpr int64_t kLeaseMs = 10'000;
const std::string kScene(64, 'c');

// The wall clock as the system sets it, a steady clock beside it, and the state
// machine on the server's clock made of both.
struct JumpingClocks : test::ScratchStore {
    explicit JumpingClocks(const std::string& name)
        : ScratchStore(name, kScene), steady(5'000), server(clock, steady), jobs(db, server, {kLeaseMs, 3}),
          worker(addWorker()) {
        jobs.create({kScene, "job", 0, {{"passes", 10}}, 10, ""});
    }
    void elapse(int64_t ms) {  // real time passes: both clocks move
        clock.advanceMs(ms);
        steady.advanceMs(ms);
    }
    ManualClock steady;
    SteadyWallClock server;
    JobStateMachine jobs;
    std::string worker;
};

}  // namespace

TEST(ClockJump, TheServerClockStartsAtTheWallClockAndIgnoresItsJumps) {
    ManualClock wall(1'800'000'000'000), steady(42);
    const SteadyWallClock c(wall, steady);
    EXPECT_EQ(c.nowMs(), 1'800'000'000'000);
    wall.advanceMs(kHourMs);
    EXPECT_EQ(c.nowMs(), 1'800'000'000'000);
    wall.advanceMs(-2 * kHourMs);
    EXPECT_EQ(c.nowMs(), 1'800'000'000'000);
    steady.advanceMs(1234);
    EXPECT_EQ(c.nowMs(), 1'800'000'001'234);
    c.sleepMs(10);  // sleeps on the steady clock
    EXPECT_EQ(steady.nowMs(), 42 + 1234 + 10);
}

TEST(ClockJump, AJumpForwardExpiresNoLiveLease) {
    JumpingClocks f("clock_forward");
    auto lease = f.jobs.leaseNext(f.worker);
    ASSERT_TRUE(lease);
    f.elapse(2'000);
    f.clock.advanceMs(kHourMs);  // the system clock is set an hour ahead
    EXPECT_EQ(f.jobs.sweep(), 0) << "a jump forward expired a lease whose worker is alive";
    EXPECT_EQ(f.jobs.heartbeat(lease->first.id, 3, std::nullopt), LeaseStatus::kOk);
    f.elapse(kLeaseMs - 1);
    EXPECT_EQ(f.jobs.sweep(), 0);
    EXPECT_EQ(f.jobs.heartbeat(lease->first.id, 4, std::nullopt), LeaseStatus::kOk);
}

TEST(ClockJump, AJumpBackKeepsNoDeadLeaseAlive) {
    JumpingClocks f("clock_back");
    auto lease = f.jobs.leaseNext(f.worker);
    ASSERT_TRUE(lease);
    f.clock.advanceMs(-kHourMs);  // the system clock is set an hour back; the worker dies
    f.elapse(kLeaseMs - 1);
    EXPECT_EQ(f.jobs.sweep(), 0);
    f.elapse(2);
    EXPECT_EQ(f.jobs.sweep(), 1) << "a jump back kept a dead worker's lease for an hour";
    EXPECT_EQ(f.jobs.heartbeat(lease->first.id, 5, std::nullopt), LeaseStatus::kExpired);
}

// What the server used before, the system clock alone, fails both: the same scenario
// on the wall clock expires the live lease at once (and, set back, would keep the dead
// one for an hour and ten seconds).
TEST(ClockJump, TheWallClockAloneWouldExpireTheLiveLease) {
    test::ScratchStore s("clock_wall", kScene);
    JobStateMachine jobs(s.db, s.clock, {kLeaseMs, 3});
    jobs.create({kScene, "job", 0, {{"passes", 10}}, 10, ""});
    const std::string worker = s.addWorker();
    ASSERT_TRUE(jobs.leaseNext(worker));
    s.clock.advanceMs(kHourMs);
    EXPECT_EQ(jobs.sweep(), 1);
}

}  // namespace pf::server
