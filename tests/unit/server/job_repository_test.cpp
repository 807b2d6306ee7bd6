// server/jobs/job_repository.cpp: every write on a real SQLite file in a temp directory,
// read back through the repository and, where the point is what the file holds, with
// plain SQL beside it. No state machine: these are the statements it is built from.
#include <gtest/gtest.h>

#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "jobs/job_repository.h"
#include "store/catalog.h"
#include "store/database.h"
#include "store/ids.h"
#include "support/job_store.h"

namespace pf::server {
namespace {

const std::string kScene(64, 'r');

struct Store : test::ScratchStore {
    explicit Store(const std::string& name) : ScratchStore(name, kScene), repo(db), worker(addWorker()) {}
    // A queued job inserted at `nowMs`, as JobStateMachine::create would.
    std::string job(const std::string& owner = "default", int priority = 0, const std::string& batchId = "",
                    std::optional<int> frame = std::nullopt, int64_t nowMs = 1000) {
        NewJob n;
        n.sceneId = kScene;
        n.name = "job " + std::to_string(++made);
        n.priority = priority;
        n.settings = {{"passes", 8}, {"width", 32}};
        n.passesTotal = 8;
        n.owner = owner;
        n.batchId = batchId;
        n.frame = frame;
        const std::string id = newJobId();
        repo.insertJob(id, n, nowMs);
        return id;
    }
    LeaseRecord lease(const std::string& jobId, int64_t expiresMs, LeaseState state = LeaseState::kActive) {
        LeaseRecord l{newLeaseId(), jobId, worker, state, 2, 500, expiresMs};
        repo.insertLease(l);
        return l;
    }
    // One column of one row, as text (NULL: "NULL"), straight from SQLite.
    std::string column(const std::string& sql, const std::string& id) {
        Statement s = db.prepare(sql);
        s.bind(1, id);
        if (!s.step()) return "no row";
        return s.isNull(0) ? "NULL" : s.text(0);
    }
    int count(const std::string& sql, const std::string& id) {
        Statement s = db.prepare(sql);
        s.bind(1, id);
        s.step();
        return int(s.integer(0));
    }
    JobRepository repo;
    std::string worker;
    int made = 0;
};

TEST(JobRepository, InsertedJobReadsBackEveryField) {
    Store st("repo-insert");
    NewJob n;
    n.sceneId = kScene;
    n.name = "hero";
    n.priority = 7;
    n.settings = {{"passes", 12}, {"width", 64}};
    n.passesTotal = 12;
    n.idempotencyKey = "key-1";
    n.labels = {{"shot", "010"}};
    n.owner = "alice";
    const std::string id = newJobId();
    st.repo.insertJob(id, n, 4242);
    const std::optional<JobRecord> j = st.repo.job(id);
    ASSERT_TRUE(j);
    EXPECT_EQ(j->sceneId, kScene);
    EXPECT_EQ(j->name, "hero");
    EXPECT_EQ(j->state, JobState::kQueued);
    EXPECT_EQ(st.column("SELECT state FROM jobs WHERE id = ?", id), "queued") << "the wire name in the file";
    EXPECT_EQ(j->priority, 7);
    EXPECT_EQ(j->settings, n.settings);
    EXPECT_EQ(j->passesTotal, 12);
    EXPECT_EQ(j->passesDone, 0);
    EXPECT_EQ(j->labels, n.labels);
    EXPECT_EQ(j->owner, "alice");
    EXPECT_EQ(j->createdMs, 4242);
    EXPECT_EQ(j->updatedMs, 4242);
    EXPECT_FALSE(j->startedMs);
    EXPECT_FALSE(j->finishedMs);
    EXPECT_TRUE(j->batchId.empty());
    EXPECT_FALSE(j->frame);
    EXPECT_EQ(st.column("SELECT batch_id FROM jobs WHERE id = ?", id), "NULL") << "no batch is NULL, not ''";
    EXPECT_EQ(st.repo.jobIdByIdempotencyKey("key-1"), id);
    EXPECT_FALSE(st.repo.jobIdByIdempotencyKey(""));
    EXPECT_FALSE(st.repo.jobIdByIdempotencyKey("key-2"));
    EXPECT_FALSE(st.repo.batchIdByIdempotencyKey("key-1")) << "a job's key is not a batch's";
    // Creation order: a later job lists first, whatever its id.
    const std::string later = st.job("alice");
    const std::vector<JobRecord> listed = st.repo.list({}, 10, 0);
    ASSERT_EQ(listed.size(), 2u);
    EXPECT_EQ(listed[0].id, later);
    EXPECT_EQ(listed[1].id, id);
}

TEST(JobRepository, EveryJobStateRoundTripsThroughSql) {
    Store st("repo-states");
    const std::string id = st.job();
    for (JobState s : api::kAllJobStates) {
        st.repo.setJobState(id, s, 2000);
        EXPECT_EQ(st.repo.job(id)->state, s) << api::toString(s);
        EXPECT_EQ(st.column("SELECT state FROM jobs WHERE id = ?", id), api::toString(s));
        JobFilter byState;
        byState.state = s;
        EXPECT_EQ(st.repo.list(byState, 10, 0).size(), 1u) << api::toString(s);
        const std::map<JobState, int> counts = st.repo.countByState();
        EXPECT_EQ(counts.size(), std::size(api::kAllJobStates)) << "every state present";
        for (const auto& [state, n] : counts) EXPECT_EQ(n, state == s ? 1 : 0) << api::toString(state);
    }
}

TEST(JobRepository, StartAndFinishTimesAreSetWhereTheyBelong) {
    Store st("repo-times");
    const std::string id = st.job();
    st.repo.setJobState(id, JobState::kLeased, 2000);
    EXPECT_FALSE(st.repo.job(id)->startedMs) << "leased is not started";
    EXPECT_EQ(st.repo.job(id)->updatedMs, 2000);
    st.repo.setJobState(id, JobState::kRunning, 3000);
    EXPECT_EQ(st.repo.job(id)->startedMs, 3000);
    // Requeued and run again: the first start stays.
    st.repo.setJobState(id, JobState::kQueued, 4000);
    st.repo.setJobState(id, JobState::kRunning, 5000);
    EXPECT_EQ(st.repo.job(id)->startedMs, 3000);
    EXPECT_FALSE(st.repo.job(id)->finishedMs);
    st.repo.setJobState(id, JobState::kDone, 6000);
    EXPECT_EQ(st.repo.job(id)->finishedMs, 6000);
    EXPECT_EQ(st.repo.job(id)->updatedMs, 6000);
    EXPECT_TRUE(st.repo.job(id)->terminal());
    for (JobState final : {JobState::kFailed, JobState::kCancelled}) {
        const std::string other = st.job();
        st.repo.setJobState(other, final, 7000);
        EXPECT_EQ(st.repo.job(other)->finishedMs, 7000) << api::toString(final);
        EXPECT_FALSE(st.repo.job(other)->startedMs);
    }
}

TEST(JobRepository, ANameNoEnumKnowsIsAStoreErrorNotADefault) {
    Store st("repo-unknown");
    const std::string id = st.job();
    const LeaseRecord l = st.lease(id, 9000);
    st.db.execute("UPDATE jobs SET state = 'paused' WHERE id = ?", {id});
    EXPECT_THROW(st.repo.job(id), StoreError);
    EXPECT_THROW(st.repo.countByState(), StoreError);
    st.db.execute("UPDATE leases SET state = 'released' WHERE id = ?", {l.id});
    EXPECT_THROW(st.repo.lease(l.id), StoreError);
}

TEST(JobRepository, PassReportsCheckpointsPreviewsResultsAndFailures) {
    Store st("repo-passes");
    const std::string id = st.job();
    st.repo.setJobWorker(id, st.worker);
    EXPECT_EQ(st.repo.job(id)->workerId, st.worker);
    st.repo.recordProgress(id, 3, 0.25, 5000);
    JobRecord j = *st.repo.job(id);
    EXPECT_EQ(j.passesDone, 3);
    EXPECT_EQ(j.errorEstimate, 0.25);
    EXPECT_EQ(j.updatedMs, 5000);
    st.repo.recordProgress(id, 4, std::nullopt, 6000);
    EXPECT_FALSE(st.repo.job(id)->errorEstimate) << "no estimate is NULL";
    EXPECT_EQ(st.column("SELECT error_estimate FROM jobs WHERE id = ?", id), "NULL");
    st.repo.recordCheckpoint(id, 4);
    EXPECT_EQ(st.repo.job(id)->checkpointPasses, 4);
    EXPECT_FALSE(st.repo.job(id)->hasPreview);
    st.repo.markPreview(id);
    EXPECT_TRUE(st.repo.job(id)->hasPreview);
    st.repo.recordFailure(id, 2, "GPU lost");
    j = *st.repo.job(id);
    EXPECT_EQ(j.failures, 2);
    EXPECT_EQ(j.errorMessage, "GPU lost");
    EXPECT_TRUE(j.workerId.empty()) << "a lost lease frees the job of its worker";
    EXPECT_EQ(j.passesDone, 4) << "a failure keeps the passes";
    st.repo.recordResult(id, 8, 0.01);
    j = *st.repo.job(id);
    EXPECT_TRUE(j.hasResult);
    EXPECT_EQ(j.passesDone, 8);
    EXPECT_EQ(j.errorEstimate, 0.01);
    EXPECT_EQ(j.state, JobState::kQueued) << "no write but setJobState moves the state";
}

TEST(JobRepository, LimitCountsByOwnerAndQueue) {
    Store st("repo-limits");
    const std::string a1 = st.job("alice"), a2 = st.job("alice"), b1 = st.job("bob");
    EXPECT_EQ(st.repo.countQueued(), 3);
    EXPECT_EQ(st.repo.countLive("alice"), 2);
    st.repo.setJobState(a1, JobState::kRunning, 2000);
    st.repo.setJobState(a2, JobState::kDone, 2000);
    EXPECT_EQ(st.repo.countQueued(), 1);
    EXPECT_EQ(st.repo.countLive("alice"), 1) << "running is live, done is not";
    EXPECT_EQ(st.repo.countLive("bob"), 1);
    EXPECT_EQ(st.repo.countLive("carol"), 0);
}

TEST(JobRepository, LeasesAreWrittenExtendedExpiredAndCancelled) {
    Store st("repo-leases");
    const std::string id = st.job(), other = st.job();
    const LeaseRecord l = st.lease(id, 9000);
    const std::optional<LeaseRecord> read = st.repo.lease(l.id);
    ASSERT_TRUE(read);
    EXPECT_EQ(read->jobId, id);
    EXPECT_EQ(read->workerId, st.worker);
    EXPECT_EQ(read->state, LeaseState::kActive);
    EXPECT_EQ(read->startPass, 2);
    EXPECT_EQ(read->createdMs, 500);
    EXPECT_EQ(read->expiresMs, 9000);
    EXPECT_EQ(st.column("SELECT state FROM leases WHERE id = ?", l.id), "active");
    // Expired at or after its expiry, not before.
    EXPECT_TRUE(st.repo.expiredLeases(8999).empty());
    ASSERT_EQ(st.repo.expiredLeases(9000).size(), 1u);
    st.repo.setLeaseExpiry(l.id, 12000);
    EXPECT_TRUE(st.repo.expiredLeases(11999).empty()) << "a heartbeat moves the expiry";
    EXPECT_EQ(st.repo.lease(l.id)->expiresMs, 12000);
    // Cancelling the job's leases touches only its active ones.
    const LeaseRecord done = st.lease(id, 9000, LeaseState::kDone);
    const LeaseRecord others = st.lease(other, 9000);
    EXPECT_EQ(st.repo.activeLeases(), 2);
    st.repo.cancelActiveLeases(id);
    EXPECT_EQ(st.repo.lease(l.id)->state, LeaseState::kCancelled);
    EXPECT_EQ(st.repo.lease(done.id)->state, LeaseState::kDone);
    EXPECT_EQ(st.repo.lease(others.id)->state, LeaseState::kActive);
    ASSERT_EQ(st.repo.activeLeaseList().size(), 1u);
    EXPECT_EQ(st.repo.activeLeaseList()[0].id, others.id);
    const std::vector<LeaseRecord> late = st.repo.expiredLeases(1'000'000);
    ASSERT_EQ(late.size(), 1u) << "a cancelled or done lease never expires";
    EXPECT_EQ(late[0].id, others.id);
    for (LeaseState s : kAllLeaseStates) {
        st.repo.setLeaseState(others.id, s);
        EXPECT_EQ(st.repo.lease(others.id)->state, s) << toString(s);
        EXPECT_EQ(st.column("SELECT state FROM leases WHERE id = ?", others.id), toString(s));
    }
}

TEST(JobRepository, BatchSumsFollowItsFrames) {
    Store st("repo-batch");
    NewBatch n;
    n.sceneId = kScene;
    n.name = "shots";
    n.settings = {{"passes", 8}};
    n.frames = {{{{"passes", 8}}, 8}, {{{"passes", 8}}, 8}, {{{"passes", 8}}, 8}};
    n.idempotencyKey = "batch-key";
    const std::string batchId = newBatchId();
    st.repo.insertBatch(batchId, n, 1000);
    std::vector<std::string> frames;
    for (int i = 0; i < 3; ++i) {
        frames.push_back(st.job("default", 0, batchId, i));
        st.repo.addToBatch(batchId, JobState::kQueued, 1, 0);
        st.repo.addToBatchPassesTotal(batchId, 8);
    }
    const std::optional<BatchRecord> b = st.repo.batch(batchId);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->frames, 3);
    EXPECT_EQ(b->createdMs, 1000);
    EXPECT_EQ(st.repo.batchIdByIdempotencyKey("batch-key"), batchId);
    EXPECT_EQ(st.repo.batchJobIds(batchId), frames) << "frame order";
    auto expectSumsMatchTheJobs = [&](const char* when) {
        const BatchSummary kept = st.repo.batchSummary(batchId), counted = st.repo.recountedBatchSummary(batchId);
        EXPECT_EQ(kept.state, counted.state) << when;
        EXPECT_EQ(kept.counts, counted.counts) << when;
        EXPECT_EQ(kept.passesDone, counted.passesDone) << when;
        EXPECT_EQ(kept.passesTotal, counted.passesTotal) << when;
        EXPECT_EQ(kept.startedMs, counted.startedMs) << when;
        EXPECT_EQ(kept.finishedMs, counted.finishedMs) << when;
    };
    BatchSummary s = st.repo.batchSummary(batchId);
    EXPECT_EQ(s.state, BatchState::kQueued);
    EXPECT_EQ(s.counts.at(JobState::kQueued), 3);
    EXPECT_EQ(s.passesTotal, 24);
    expectSumsMatchTheJobs("queued");

    // Frame 0 runs, with a pass report of 3 passes.
    st.repo.setJobState(frames[0], JobState::kRunning, 2000);
    st.repo.moveBatchFrame(batchId, JobState::kQueued, JobState::kRunning, 0, 2000);
    st.repo.recordProgress(frames[0], 3, std::nullopt, 2500);
    st.repo.addToBatch(batchId, JobState::kRunning, 0, 3);
    s = st.repo.batchSummary(batchId);
    EXPECT_EQ(s.state, BatchState::kRunning);
    EXPECT_EQ(s.startedMs, 2000);
    EXPECT_EQ(s.passesDone, 3);
    expectSumsMatchTheJobs("one running");

    // Frame 1 runs later: the batch's start stays the first one.
    st.repo.setJobState(frames[1], JobState::kRunning, 3000);
    st.repo.moveBatchFrame(batchId, JobState::kQueued, JobState::kRunning, 0, 3000);
    EXPECT_EQ(st.repo.batchSummary(batchId).startedMs, 2000);
    // Frame 0 done after 3 of its 8 passes (target error): it counts all 8.
    st.repo.setJobState(frames[0], JobState::kDone, 4000);
    st.repo.moveBatchFrame(batchId, JobState::kRunning, JobState::kDone, 8 - 3, 4000);
    s = st.repo.batchSummary(batchId);
    EXPECT_EQ(s.passesDone, 8);
    EXPECT_FALSE(s.finishedMs) << "no end while a frame is live";
    expectSumsMatchTheJobs("one done");

    // The rest cancelled: partial, finished at the last end.
    st.repo.setBatchCancelled(batchId, 5000);
    st.repo.setJobState(frames[1], JobState::kCancelled, 5000);
    st.repo.moveBatchFrame(batchId, JobState::kRunning, JobState::kCancelled, 0, 5000);
    st.repo.setJobState(frames[2], JobState::kCancelled, 5500);
    st.repo.moveBatchFrame(batchId, JobState::kQueued, JobState::kCancelled, 0, 5500);
    s = st.repo.batchSummary(batchId);
    EXPECT_EQ(s.state, BatchState::kPartial);
    EXPECT_EQ(s.finishedMs, 5500);
    EXPECT_EQ(st.repo.batch(batchId)->cancelledMs, 5000);
    expectSumsMatchTheJobs("finished");
    EXPECT_EQ(st.count("SELECT n_cancelled FROM batches WHERE id = ?", batchId), 2);
    EXPECT_EQ(st.count("SELECT n_queued + n_leased + n_running FROM batches WHERE id = ?", batchId), 0);

    // No such batch: zeros for every state, queued.
    const BatchSummary none = st.repo.batchSummary("batch_0000000000000000");
    EXPECT_EQ(none.counts.size(), std::size(api::kAllJobStates));
    EXPECT_EQ(none.passesTotal, 0);
}

TEST(JobRepository, DeletesTakeTheirLeasesAndEventsOnly) {
    Store st("repo-delete");
    const std::string gone = st.job(), kept = st.job();
    st.lease(gone, 9000);
    const LeaseRecord keptLease = st.lease(kept, 9000);
    st.repo.addEvent(gone, api::EventType::kState, {{"state", "queued"}}, 1000);
    st.repo.addEvent(kept, api::EventType::kState, {{"state", "queued"}}, 1000);
    st.repo.deleteJob(gone);
    EXPECT_FALSE(st.repo.job(gone));
    EXPECT_EQ(st.count("SELECT COUNT(*) FROM leases WHERE job_id = ?", gone), 0);
    EXPECT_EQ(st.count("SELECT COUNT(*) FROM events WHERE job_id = ?", gone), 0);
    EXPECT_TRUE(st.repo.job(kept));
    EXPECT_TRUE(st.repo.lease(keptLease.id));
    EXPECT_EQ(st.repo.eventsAfter(kept, 0).size(), 1u);

    NewBatch n;
    n.sceneId = kScene;
    n.frames = {{{{"passes", 8}}, 8}, {{{"passes", 8}}, 8}};
    const std::string batchId = newBatchId();
    st.repo.insertBatch(batchId, n, 1000);
    const std::string f0 = st.job("default", 0, batchId, 0), f1 = st.job("default", 0, batchId, 1);
    st.lease(f0, 9000);
    st.repo.addEvent(f1, api::EventType::kState, {{"state", "queued"}}, 1000);
    st.repo.addEvent(batchId, api::EventType::kProgress, {{"passes", 0}}, 1000);
    st.repo.deleteBatch(batchId);
    EXPECT_FALSE(st.repo.batch(batchId));
    EXPECT_FALSE(st.repo.job(f0));
    EXPECT_FALSE(st.repo.job(f1));
    EXPECT_EQ(st.count("SELECT COUNT(*) FROM leases WHERE job_id = ?", f0), 0);
    EXPECT_TRUE(st.repo.eventsAfter(f1, 0).empty());
    EXPECT_TRUE(st.repo.eventsAfter(batchId, 0).empty()) << "the batch's own stream too";
    EXPECT_TRUE(st.repo.job(kept)) << "a lone job outlives another batch";
    EXPECT_EQ(st.repo.eventsAfter(kept, 0).size(), 1u);
}

TEST(JobRepository, EventsAppendInOrderPerStream) {
    Store st("repo-events");
    const std::string id = st.job(), other = st.job();
    st.repo.addEvent(id, api::EventType::kState, {{"state", "queued"}}, 1000);
    st.repo.addEvent(other, api::EventType::kState, {{"state", "queued"}}, 1000);
    st.repo.addEvent(id, api::EventType::kProgress, {{"passes", 1}}, 1100);
    st.repo.addEvent(id, api::EventType::kTiles, {{"version", 1}}, 1200);
    const std::vector<EventRecord> all = st.repo.eventsAfter(id, 0);
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(all[0].type, "state");
    EXPECT_EQ(all[1].type, "progress");
    EXPECT_EQ(all[1].data["passes"], 1);
    EXPECT_EQ(all[2].type, "tiles");
    EXPECT_LT(all[0].id, all[1].id);
    EXPECT_LT(all[1].id, all[2].id);
    const std::vector<EventRecord> after = st.repo.eventsAfter(id, all[0].id);
    ASSERT_EQ(after.size(), 2u);
    EXPECT_EQ(after[0].id, all[1].id);
    EXPECT_EQ(st.repo.eventsAfter(id, 0, 1).size(), 1u) << "the limit";
    EXPECT_EQ(st.repo.eventsAfter(other, 0).size(), 1u);
    EXPECT_EQ(st.column("SELECT created_ms FROM events WHERE job_id = ? ORDER BY id DESC LIMIT 1", id), "1200");
}

TEST(JobRepository, WorkerFailuresInARowQuarantineAtTheLimit) {
    Store st("repo-quarantine");
    st.repo.recordWorkerFailure(st.worker, 3, 50'000);
    st.repo.recordWorkerFailure(st.worker, 3, 50'000);
    EXPECT_FALSE(st.repo.quarantinedUntil(st.worker, 1000)) << "two in a row, limit three";
    st.repo.recordWorkerSuccess(st.worker);
    st.repo.recordWorkerFailure(st.worker, 3, 50'000);
    st.repo.recordWorkerFailure(st.worker, 3, 50'000);
    EXPECT_FALSE(st.repo.quarantinedUntil(st.worker, 1000)) << "a success starts the count again";
    st.repo.recordWorkerFailure(st.worker, 3, 60'000);
    EXPECT_EQ(st.repo.quarantinedUntil(st.worker, 1000), 60'000);
    EXPECT_EQ(st.repo.quarantinedUntil(st.worker, 59'999), 60'000);
    EXPECT_FALSE(st.repo.quarantinedUntil(st.worker, 60'000)) << "the cool-down ends at its time";
    WorkerRecord w = *st.catalog.worker(st.worker);
    EXPECT_EQ(w.failures, 5);
    EXPECT_EQ(w.consecutiveFailures, 3);
    // Every failure past the limit restarts the cool-down.
    st.repo.recordWorkerFailure(st.worker, 3, 90'000);
    EXPECT_EQ(st.repo.quarantinedUntil(st.worker, 1000), 90'000);
    EXPECT_TRUE(st.repo.enableWorker(st.worker));
    EXPECT_FALSE(st.repo.quarantinedUntil(st.worker, 1000));
    w = *st.catalog.worker(st.worker);
    EXPECT_EQ(w.consecutiveFailures, 0);
    EXPECT_EQ(w.failures, 6) << "enabling forgets the run, not the total";
    EXPECT_FALSE(st.repo.enableWorker("wkr_0000000000000000"));
    EXPECT_FALSE(st.repo.quarantinedUntil("wkr_0000000000000000", 0));
    st.repo.recordWorkerSeen(st.worker, 77'000);
    EXPECT_EQ(st.catalog.worker(st.worker)->lastSeenMs, 77'000);
}

TEST(JobRepository, FairLeasingQueries) {
    Store st("repo-fair");
    EXPECT_FALSE(st.repo.topQueuedPriority());
    const std::string lowLone = st.job("default", 0);
    const std::string lone = st.job("default", 5);
    NewBatch n;
    n.sceneId = kScene;
    n.frames = {{{{"passes", 8}}, 8}, {{{"passes", 8}}, 8}};
    const std::string batchId = newBatchId();
    st.repo.insertBatch(batchId, n, 1000);
    const std::string f0 = st.job("default", 5, batchId, 0), f1 = st.job("default", 5, batchId, 1);
    EXPECT_EQ(st.repo.topQueuedPriority(), 5);
    EXPECT_EQ(st.repo.oldestQueuedLoneJob(5)->first, lone);
    EXPECT_EQ(st.repo.oldestQueuedLoneJob(0)->first, lowLone);
    EXPECT_FALSE(st.repo.oldestQueuedLoneJob(3));
    EXPECT_EQ(st.repo.nextQueuedBatch(5, ""), batchId);
    EXPECT_FALSE(st.repo.nextQueuedBatch(5, batchId)) << "one batch";
    EXPECT_FALSE(st.repo.nextQueuedBatch(0, "")) << "none at priority 0";
    EXPECT_EQ(st.repo.oldestQueuedBatchJob(5, batchId)->first, f0);
    EXPECT_EQ(st.repo.oldestQueuedBatchJob(5, batchId)->second, st.count("SELECT seq FROM jobs WHERE id = ?", f0));
    EXPECT_LT(st.count("SELECT seq FROM jobs WHERE id = ?", f0), st.count("SELECT seq FROM jobs WHERE id = ?", f1));
    EXPECT_EQ(st.repo.activeBatchJobs(batchId), 0);
    st.repo.setJobState(f0, JobState::kLeased, 2000);
    EXPECT_EQ(st.repo.activeBatchJobs(batchId), 1);
    EXPECT_EQ(st.repo.oldestQueuedBatchJob(5, batchId)->first, f1);
    st.repo.setJobState(f1, JobState::kRunning, 2000);
    EXPECT_EQ(st.repo.activeBatchJobs(batchId), 2);
    EXPECT_FALSE(st.repo.nextQueuedBatch(5, "")) << "nothing of it queued";
    st.repo.setJobState(lone, JobState::kLeased, 2000);
    EXPECT_EQ(st.repo.topQueuedPriority(), 0);
}

}  // namespace
}  // namespace pf::server
