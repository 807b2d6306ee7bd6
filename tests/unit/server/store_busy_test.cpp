// A busy store (issue 16, store/busy_retry.h) on a real SQLite file: a second
// connection, as an operator's sqlite3 shell or a backup would, holds the write lock.
// Held briefly, a lease and a heartbeat wait and then happen exactly once with every
// event; held past the bound, the call fails as busy (by SQLite's result code) and
// changes nothing, and the retries are counted.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>

#include "job_state_machine.h"
#include "store/catalog.h"
#include "store/busy_retry.h"
#include "store/database.h"
#include "support/sqlite_lock_holder.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

using namespace std::chrono;
const std::string kScene(64, 'c');

struct Store {
    explicit Store(const std::string& name, int maxWaitMs)
        : dir(test::scratchDir(name)), db(dir / "photonfarm.db", {10, maxWaitMs}), catalog(db, clock),
          jobs(db, clock, {10'000, 3}) {
        SceneRecord s;
        s.id = kScene;
        s.format = "glb";
        catalog.addScene(s);
        worker = catalog.addWorker({"", "w"}).id;
    }
    int count(const std::string& sql) {
        Statement s = db.prepare(sql);
        s.step();
        return int(s.integer(0));
    }
    std::filesystem::path dir;
    ManualClock clock;
    Database db;
    Catalog catalog;
    JobStateMachine jobs;
    std::string worker;
};

double secondsSince(steady_clock::time_point t) { return duration<double>(steady_clock::now() - t).count(); }

// The back-off alone, on a manual clock: 5 ms doubling, the last wait cut to the bound,
// then busy; a busy answer that clears is run again until it does.
TEST(BusyStore, TheBackOffRunsOnTheClockItIsGivenAndStopsAtTheBound) {
    ManualClock clock(0);
    BusyRetry retry({10, 300}, clock);
    std::vector<int64_t> at;
    EXPECT_EQ(retry.run([&] {
        at.push_back(clock.nowMs());
        return SQLITE_BUSY;
    }), SQLITE_BUSY);
    EXPECT_EQ(at, (std::vector<int64_t>{0, 5, 15, 35, 75, 155, 300}));
    EXPECT_EQ(retry.stats().retries, 6u);
    EXPECT_EQ(retry.stats().exhausted, 1u);
    EXPECT_DOUBLE_EQ(retry.stats().waitedSeconds, 0.3);

    int left = 2;
    EXPECT_EQ(retry.run([&] { return left-- > 0 ? SQLITE_LOCKED : SQLITE_DONE; }), SQLITE_DONE);
    EXPECT_EQ(retry.stats().retries, 8u);
    EXPECT_EQ(retry.stats().exhausted, 1u);
    EXPECT_EQ(clock.nowMs(), 315) << "5 and 10 ms more";
}

TEST(BusyStore, ALockHeldBrieflyDelaysALeaseAndAHeartbeatButEachHappensOnce) {
    Store st("busy_brief", 5000);
    const std::string job = st.jobs.create({kScene, "j", 0, {}, 4, ""}).first.id;
    {
        test::SqliteLockHolder other(st.dir / "photonfarm.db");
        other.releaseAfter(400ms);
        const auto start = steady_clock::now();
        auto lease = st.jobs.leaseNext(st.worker);
        ASSERT_TRUE(lease);
        EXPECT_GE(secondsSince(start), 0.35) << "it waited for the other connection";
    }
    const uint64_t retries = st.db.busyStats().retries;
    EXPECT_GT(retries, 0u);
    EXPECT_GT(st.db.busyStats().waitedSeconds, 0.2);
    EXPECT_EQ(st.db.busyStats().exhausted, 0u);
    EXPECT_FALSE(st.jobs.leaseNext(st.worker)) << "one job, one lease";
    EXPECT_EQ(st.count("SELECT COUNT(*) FROM leases"), 1);
    const std::string lease = st.jobs.activeLeaseList().at(0).id;
    {
        test::SqliteLockHolder other(st.dir / "photonfarm.db");
        other.releaseAfter(300ms);
        EXPECT_EQ(st.jobs.heartbeat(lease, 2, 0.5), LeaseStatus::kOk);
    }
    EXPECT_GT(st.db.busyStats().retries, retries);
    // queued, leased, running and one progress event: none lost, none twice.
    std::vector<std::string> types;
    for (const auto& e : st.jobs.eventsAfter(job, 0)) types.push_back(e.type);
    EXPECT_EQ(types, (std::vector<std::string>{"state", "state", "state", "progress"}));
    EXPECT_EQ(st.jobs.job(job)->passesDone, 2);
}

TEST(BusyStore, ALockHeldPastTheBoundIsABusyErrorThatChangesNothing) {
    Store st("busy_long", 300);
    const std::string job = st.jobs.create({kScene, "j", 0, {}, 4, ""}).first.id;
    {
        test::SqliteLockHolder other(st.dir / "photonfarm.db");
        const auto start = steady_clock::now();
        try {
            st.jobs.leaseNext(st.worker);
            ADD_FAILURE() << "leased through a held lock";
        } catch (const StoreError& e) {
            EXPECT_TRUE(e.busy()) << e.what() << " (code " << e.sqliteCode() << ")";
            EXPECT_EQ(e.sqliteCode() & 0xff, SQLITE_BUSY);
        }
        EXPECT_GE(secondsSince(start), 0.29);
        EXPECT_LT(secondsSince(start), 3.0) << "the wait is bounded";
        EXPECT_EQ(st.db.busyStats().exhausted, 1u);
    }
    EXPECT_EQ(st.jobs.job(job)->state, JobState::kQueued);
    EXPECT_EQ(st.count("SELECT COUNT(*) FROM leases"), 0);
    EXPECT_EQ(st.jobs.eventsAfter(job, 0).size(), 1u) << "only the queued event";
    ASSERT_TRUE(st.jobs.leaseNext(st.worker)) << "the store works again once the lock is gone";
    EXPECT_EQ(st.count("SELECT COUNT(*) FROM leases"), 1);
    // Another error is not busy.
    try {
        st.db.execute("INSERT INTO no_such_table VALUES (1)");
        ADD_FAILURE();
    } catch (const StoreError& e) {
        EXPECT_FALSE(e.busy()) << e.what();
        EXPECT_EQ(e.sqliteCode(), SQLITE_ERROR);
    }
}

}  // namespace
}  // namespace pf::server
