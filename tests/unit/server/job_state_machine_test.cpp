// server/job_state_machine.cpp on a real SQLite file with a manual clock.
#include <gtest/gtest.h>

#include "job_state_machine.h"
#include "store/catalog.h"
#include "store/database.h"
#include "support/job_store.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

const std::string kScene(64, 'a');

struct Fixture : test::ScratchStore {
    explicit Fixture(const std::string& name, int retryLimit = 3)
        : ScratchStore(name, kScene), jobs(db, clock, {10'000, retryLimit}), worker(addWorker()) {}
    JobRecord submit(const std::string& key = "") {
        return jobs.create({kScene, "job", 0, {{"passes", 10}}, 10, key}).first;
    }
    JobStateMachine jobs;
    std::string worker;
};

TEST(JobStateMachine, RunsQueuedLeasedRunningDone) {
    Fixture f("lifecycle");
    EXPECT_EQ(f.db.journalMode(), "wal");
    EXPECT_EQ(f.db.schemaVersion(), Database::latestSchemaVersion());
    const JobRecord job = f.submit();
    EXPECT_EQ(job.state, JobState::kQueued);
    auto lease = f.jobs.leaseNext(f.worker);
    ASSERT_TRUE(lease);
    EXPECT_EQ(lease->second.state, JobState::kLeased);
    EXPECT_FALSE(f.jobs.leaseNext(f.worker)) << "one job, one lease";
    EXPECT_EQ(f.jobs.heartbeat(lease->first.id, 3, 0.5), LeaseStatus::kOk);
    EXPECT_EQ(f.jobs.job(job.id)->state, JobState::kRunning);
    EXPECT_EQ(f.jobs.job(job.id)->passesDone, 3);
    EXPECT_EQ(f.jobs.complete(lease->first.id, 10, 0.1), LeaseStatus::kOk);
    EXPECT_EQ(f.jobs.job(job.id)->state, JobState::kDone);
    EXPECT_EQ(f.jobs.heartbeat(lease->first.id, 10, 0.1), LeaseStatus::kMovedOn);
    std::vector<std::string> states;
    int64_t last = 0;
    for (const auto& e : f.jobs.eventsAfter(job.id, 0)) {
        EXPECT_GT(e.id, last);
        last = e.id;
        if (e.type == "state") states.push_back(e.data["state"]);
    }
    EXPECT_EQ(states, (std::vector<std::string>{"queued", "leased", "running", "done"}));
}

TEST(JobStateMachine, ExpiredLeaseRequeuesAndResumesFromCheckpoint) {
    Fixture f("expiry");
    const JobRecord job = f.submit();
    auto first = f.jobs.leaseNext(f.worker);
    ASSERT_TRUE(first);
    EXPECT_EQ(f.jobs.heartbeat(first->first.id, 4, std::nullopt), LeaseStatus::kOk);
    EXPECT_EQ(f.jobs.recordCheckpoint(first->first.id, 4), LeaseStatus::kOk);
    f.clock.advanceMs(9'999);
    EXPECT_EQ(f.jobs.sweep(), 0);
    f.clock.advanceMs(2);
    EXPECT_EQ(f.jobs.sweep(), 1);
    EXPECT_EQ(f.jobs.job(job.id)->state, JobState::kQueued);
    EXPECT_EQ(f.jobs.job(job.id)->failures, 1);
    EXPECT_EQ(f.jobs.heartbeat(first->first.id, 5, std::nullopt), LeaseStatus::kExpired);
    auto second = f.jobs.leaseNext(f.worker);
    ASSERT_TRUE(second);
    EXPECT_EQ(second->first.startPass, 4) << "the next lease resumes from the checkpoint";
    // The first lease's late result is refused; the job stays with the second.
    EXPECT_EQ(f.jobs.complete(first->first.id, 10, std::nullopt), LeaseStatus::kExpired);
    EXPECT_EQ(f.jobs.complete(second->first.id, 10, std::nullopt), LeaseStatus::kOk);
}

TEST(JobStateMachine, HeartbeatsKeepALeaseAlive) {
    Fixture f("keepalive");
    f.submit();
    auto lease = f.jobs.leaseNext(f.worker);
    for (int i = 0; i < 5; ++i) {
        f.clock.advanceMs(8'000);
        EXPECT_EQ(f.jobs.heartbeat(lease->first.id, i + 1, std::nullopt), LeaseStatus::kOk);
        EXPECT_EQ(f.jobs.sweep(), 0);
    }
}

TEST(JobStateMachine, FailuresRetryUpToTheLimit) {
    Fixture f("retry", 2);
    const JobRecord job = f.submit();
    auto a = f.jobs.leaseNext(f.worker);
    EXPECT_EQ(f.jobs.fail(a->first.id, "GL error"), LeaseStatus::kOk);
    EXPECT_EQ(f.jobs.job(job.id)->state, JobState::kQueued);
    auto b = f.jobs.leaseNext(f.worker);
    EXPECT_EQ(f.jobs.fail(b->first.id, "GL error again"), LeaseStatus::kOk);
    EXPECT_EQ(f.jobs.job(job.id)->state, JobState::kFailed);
    EXPECT_EQ(f.jobs.job(job.id)->errorMessage, "GL error again");
    EXPECT_FALSE(f.jobs.leaseNext(f.worker));
}

TEST(JobStateMachine, CancelReachesTheWorkerOnItsHeartbeat) {
    Fixture f("cancel");
    const JobRecord job = f.submit();
    auto lease = f.jobs.leaseNext(f.worker);
    EXPECT_EQ(f.jobs.cancel(job.id), JobStateMachine::CancelResult::kCancelled);
    EXPECT_EQ(f.jobs.heartbeat(lease->first.id, 2, std::nullopt), LeaseStatus::kCancelled);
    EXPECT_EQ(f.jobs.cancel(job.id), JobStateMachine::CancelResult::kAlreadyFinal);
    EXPECT_EQ(f.jobs.job(job.id)->state, JobState::kCancelled);
    EXPECT_TRUE(f.jobs.remove(job.id));
    EXPECT_EQ(f.jobs.heartbeat(lease->first.id, 3, std::nullopt), LeaseStatus::kUnknown);
}

TEST(JobStateMachine, IdempotencyKeyMakesOneJob) {
    Fixture f("idempotency");
    const JobRecord a = f.submit("key-1");
    const JobRecord b = f.submit("key-1");
    const JobRecord c = f.submit("key-2");
    EXPECT_EQ(a.id, b.id);
    EXPECT_NE(a.id, c.id);
    EXPECT_EQ(f.jobs.list(std::nullopt, 100, 0).size(), 2u);
}

TEST(JobStateMachine, PriorityThenAgeDecidesTheNextJob) {
    Fixture f("priority");
    const auto low = f.jobs.create({kScene, "low", 0, {}, 1, ""}).first;
    const auto high = f.jobs.create({kScene, "high", 5, {}, 1, ""}).first;
    EXPECT_EQ(f.jobs.leaseNext(f.worker)->second.id, high.id);
    EXPECT_EQ(f.jobs.leaseNext(f.worker)->second.id, low.id);
}

TEST(JobStateMachine, StateSurvivesReopeningTheStore) {
    auto dir = test::scratchDir("reopen");
    std::string jobId, leaseId;
    ManualClock clock;
    {
        Database db(dir / "photonfarm.db");
        Catalog catalog(db, clock);
        SceneRecord s;
        s.id = kScene;
        s.format = "glb";
        catalog.addScene(s);
        JobStateMachine jobs(db, clock, {10'000, 3});
        jobId = jobs.create({kScene, "j", 0, {}, 5, ""}).first.id;
        leaseId = jobs.leaseNext(catalog.addWorker({"", "w"}).id)->first.id;
        jobs.heartbeat(leaseId, 2, std::nullopt);
    }
    Database db(dir / "photonfarm.db");
    JobStateMachine jobs(db, clock, {10'000, 3});
    EXPECT_EQ(jobs.job(jobId)->state, JobState::kRunning);
    EXPECT_EQ(jobs.heartbeat(leaseId, 3, std::nullopt), LeaseStatus::kOk) << "a live lease outlives a restart";
    EXPECT_EQ(db.schemaVersion(), Database::latestSchemaVersion());
}

}  // namespace
}  // namespace pf::server
