// Batches in the state machine (one transaction for the batch and its jobs, state and
// progress derived from the jobs, the batch's event stream, cancel, delete), label
// filters, and worker quarantine after failed leases in a row.
#include <gtest/gtest.h>

#include "job_state_machine.h"
#include "store/catalog.h"
#include "store/database.h"
#include "support/job_store.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

const std::string kScene(64, 'c');

struct Farm : test::ScratchStore {
    explicit Farm(const std::string& name, JobStateMachine::Options options = {10'000, 3, 3, 60'000})
        : ScratchStore(name, kScene), jobs(db, clock, options), worker(addWorker()) {}
    BatchRecord batch(int frames, const std::string& key = "") {
        NewBatch b;
        b.sceneId = kScene;
        b.name = "shots";
        b.labels = {{"project", "demo"}};
        b.idempotencyKey = key;
        for (int i = 0; i < frames; ++i) b.frames.push_back({{{"passes", 4}, {"camera", i}}, 4});
        return jobs.createBatch(b).first;
    }
    JobStateMachine jobs;
    std::string worker;
};

// The sums the state machine keeps with each change equal the sums over the jobs.
void expectKeptSumsMatchTheJobs(JobStateMachine& jobs, const std::string& batchId) {
    const BatchSummary kept = jobs.summary(batchId), counted = jobs.recomputedSummary(batchId);
    EXPECT_EQ(kept.state, counted.state);
    EXPECT_EQ(kept.counts, counted.counts);
    EXPECT_EQ(kept.passesDone, counted.passesDone);
    EXPECT_EQ(kept.passesTotal, counted.passesTotal);
    EXPECT_EQ(kept.startedMs, counted.startedMs);
    EXPECT_EQ(kept.finishedMs, counted.finishedMs);
}

TEST(Batch, FramesBecomeJobsAndTheBatchAddsThemUp) {
    Farm f("batch-lifecycle");
    EXPECT_GE(f.db.schemaVersion(), 2);  // batches came with migration 2
    const BatchRecord b = f.batch(3);
    EXPECT_EQ(b.frames, 3);
    const auto jobs = f.jobs.batchJobs(b.id);
    ASSERT_EQ(jobs.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(jobs[i].frame, i);
        EXPECT_EQ(jobs[i].batchId, b.id);
        EXPECT_EQ(jobs[i].settings["camera"], i);
        EXPECT_EQ(jobs[i].labels["project"], "demo");
    }
    EXPECT_EQ(f.jobs.summary(b.id).state, BatchState::kQueued);
    EXPECT_EQ(f.jobs.summary(b.id).passesTotal, 12);

    auto l0 = f.jobs.leaseNext(f.worker);
    f.jobs.heartbeat(l0->first.id, 2, std::nullopt);
    BatchSummary s = f.jobs.summary(b.id);
    EXPECT_EQ(s.state, BatchState::kRunning);
    EXPECT_EQ(s.counts[JobState::kRunning], 1);
    EXPECT_EQ(s.counts[JobState::kQueued], 2);
    EXPECT_DOUBLE_EQ(s.progress(), 2.0 / 12.0);
    expectKeptSumsMatchTheJobs(f.jobs, b.id);
    f.clock.advanceMs(500);
    f.jobs.heartbeat(l0->first.id, 3, std::nullopt);
    // Frame 0 stops early (its target error): done counts all its passes.
    f.jobs.complete(l0->first.id, 3, std::nullopt);
    expectKeptSumsMatchTheJobs(f.jobs, b.id);
    // Frame 1 fails once, goes back to the queue, resumes, is done.
    auto l1 = f.jobs.leaseNext(f.worker);
    f.jobs.heartbeat(l1->first.id, 1, std::nullopt);
    f.jobs.fail(l1->first.id, "GL error");
    expectKeptSumsMatchTheJobs(f.jobs, b.id);
    for (int i = 0; i < 2; ++i) f.jobs.complete(f.jobs.leaseNext(f.worker)->first.id, 4, std::nullopt);
    s = f.jobs.summary(b.id);
    EXPECT_EQ(s.state, BatchState::kDone);
    EXPECT_DOUBLE_EQ(s.progress(), 1.0);
    EXPECT_TRUE(s.finishedMs);
    expectKeptSumsMatchTheJobs(f.jobs, b.id);

    // The batch's stream: a frame event for each state change, each followed by progress.
    int frames = 0, done = 0;
    std::string lastType;
    for (const auto& e : f.jobs.eventsAfter(b.id, 0)) {
        if (e.type == "frame") {
            ++frames;
            done += e.data["state"] == "done";
        }
        lastType = e.type;
    }
    EXPECT_EQ(frames, 3 + 5 + 2) << "frame 0 leased, running, done; frame 1 also failed back to queued once";
    EXPECT_EQ(done, 3);
    EXPECT_EQ(lastType, "progress");
}

TEST(Batch, IdempotencyKeyMakesOneBatch) {
    Farm f("batch-idempotency");
    const BatchRecord a = f.batch(2, "k"), b = f.batch(2, "k");
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(f.jobs.listBatches(10, 0).size(), 1u);
    EXPECT_EQ(f.jobs.list(std::nullopt, 100, 0).size(), 2u);
}

TEST(Batch, CancelAndMixedEndsArePartial) {
    Farm f("batch-cancel");
    const BatchRecord b = f.batch(3);
    auto l = f.jobs.leaseNext(f.worker);
    f.jobs.complete(l->first.id, 4, std::nullopt);
    EXPECT_TRUE(f.jobs.cancelBatch(b.id));
    const BatchSummary s = f.jobs.summary(b.id);
    EXPECT_EQ(s.counts.at(JobState::kDone), 1);
    EXPECT_EQ(s.counts.at(JobState::kCancelled), 2);
    EXPECT_EQ(s.state, BatchState::kPartial);
    EXPECT_TRUE(f.jobs.batch(b.id)->cancelledMs);
    expectKeptSumsMatchTheJobs(f.jobs, b.id);
    // Deleting one frame's job takes it out of the sums.
    EXPECT_TRUE(f.jobs.remove(f.jobs.batchJobs(b.id)[0].id));
    expectKeptSumsMatchTheJobs(f.jobs, b.id);
    EXPECT_EQ(f.jobs.summary(b.id).state, BatchState::kCancelled);

    const BatchRecord c = f.batch(2);
    EXPECT_TRUE(f.jobs.cancelBatch(c.id));
    EXPECT_EQ(f.jobs.summary(c.id).state, BatchState::kCancelled);
    auto removed = f.jobs.removeBatch(c.id);
    ASSERT_TRUE(removed);
    EXPECT_EQ(removed->size(), 2u);
    EXPECT_FALSE(f.jobs.batch(c.id));
    EXPECT_TRUE(f.jobs.eventsAfter(c.id, 0).empty());
    EXPECT_FALSE(f.jobs.job((*removed)[0]));
}

TEST(Batch, JobsFilterByBatchLabelAndState) {
    Farm f("batch-filter");
    const BatchRecord b = f.batch(3);
    f.jobs.create({kScene, "lone", 0, {}, 1, "", {{"project", "other"}}});
    JobFilter byBatch;
    byBatch.batchId = b.id;
    EXPECT_EQ(f.jobs.list(byBatch, 100, 0).size(), 3u);
    JobFilter byLabel;
    byLabel.labels = {{"project", "other"}};
    ASSERT_EQ(f.jobs.list(byLabel, 100, 0).size(), 1u);
    EXPECT_EQ(f.jobs.list(byLabel, 100, 0)[0].name, "lone");
    byLabel.labels = {{"project", "demo"}};
    byLabel.state = JobState::kQueued;
    EXPECT_EQ(f.jobs.list(byLabel, 100, 0).size(), 3u);
    byLabel.state = JobState::kDone;
    EXPECT_EQ(f.jobs.list(byLabel, 100, 0).size(), 0u);
}

TEST(WorkerQuarantine, FailuresInARowTakeAWorkerOutOfRotation) {
    Farm f("quarantine", {10'000, 100, 3, 60'000});
    for (int i = 0; i < 5; ++i) f.jobs.create({kScene, "j", 0, {}, 1, ""});
    // A success between failures resets the count.
    f.jobs.fail(f.jobs.leaseNext(f.worker)->first.id, "GL error");
    f.jobs.fail(f.jobs.leaseNext(f.worker)->first.id, "GL error");
    f.jobs.complete(f.jobs.leaseNext(f.worker)->first.id, 1, std::nullopt);
    EXPECT_EQ(f.catalog.worker(f.worker)->consecutiveFailures, 0);
    f.jobs.fail(f.jobs.leaseNext(f.worker)->first.id, "GL error");
    f.jobs.fail(f.jobs.leaseNext(f.worker)->first.id, "GL error");
    EXPECT_FALSE(f.jobs.quarantinedUntil(f.worker));
    // The third in a row is an expiry: it counts too.
    auto expiring = f.jobs.leaseNext(f.worker);
    ASSERT_TRUE(expiring);
    f.clock.advanceMs(10'001);
    EXPECT_EQ(f.jobs.sweep(), 1);
    auto until = f.jobs.quarantinedUntil(f.worker);
    ASSERT_TRUE(until);
    EXPECT_EQ(*until, f.clock.nowMs() + 60'000);
    EXPECT_FALSE(f.jobs.leaseNext(f.worker)) << "a quarantined worker gets no lease";
    EXPECT_EQ(f.catalog.worker(f.worker)->failures, 5);
    // Another worker still gets the work.
    const std::string other = f.catalog.addWorker({"", "other"}).id;
    auto l = f.jobs.leaseNext(other);
    ASSERT_TRUE(l);
    f.jobs.fail(l->first.id, "retry");  // (one failure: not quarantined)
    EXPECT_FALSE(f.jobs.quarantinedUntil(other));
    // The cool-down ends by itself, or a client lifts it.
    f.clock.advanceMs(60'001);
    EXPECT_FALSE(f.jobs.quarantinedUntil(f.worker));
    f.clock.advanceMs(-60'001);
    EXPECT_TRUE(f.jobs.quarantinedUntil(f.worker));
    EXPECT_TRUE(f.jobs.enableWorker(f.worker));
    EXPECT_FALSE(f.jobs.quarantinedUntil(f.worker));
    EXPECT_EQ(f.catalog.worker(f.worker)->consecutiveFailures, 0);
    EXPECT_TRUE(f.jobs.leaseNext(f.worker));
    EXPECT_FALSE(f.jobs.enableWorker("wkr_0000000000000000"));
}

}  // namespace
}  // namespace pf::server
