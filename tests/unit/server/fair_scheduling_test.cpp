// leaseNext's order on a real SQLite file with a manual clock: priority first; among
// equal priorities the group (batch, or a lone job) with the fewest active leases;
// then the oldest. And the lease query's time with 100k queued jobs, logged.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "job_state_machine.h"
#include "store/catalog.h"
#include "store/database.h"
#include "support/job_store.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

const std::string kScene(64, 'b');

struct Farm : test::ScratchStore {
    explicit Farm(const std::string& name) : ScratchStore(name, kScene, 1), jobs(db, clock, {10'000, 3}) {}
    std::string worker() { return addWorker(); }
    BatchRecord batch(int frames, int priority = 0) {
        NewBatch b;
        b.sceneId = kScene;
        b.name = "batch";
        b.priority = priority;
        for (int i = 0; i < frames; ++i) b.frames.push_back({{{"passes", 1}, {"camera", 0}}, 1});
        return jobs.createBatch(b).first;
    }
    JobRecord job(int priority = 0, const std::string& name = "preview") {
        return jobs.create({kScene, name, priority, {{"passes", 1}}, 1, ""}).first;
    }
    JobStateMachine jobs;
};

TEST(FairScheduling, APreviewJobIsNotStarvedByALargeBatch) {
    Farm f("fair-preview");
    const BatchRecord batch = f.batch(50);
    f.clock.advanceMs(1000);
    const JobRecord preview = f.job();
    const std::string a = f.worker(), b = f.worker();
    auto first = f.jobs.leaseNext(a);
    ASSERT_TRUE(first);
    EXPECT_EQ(first->second.batchId, batch.id) << "the batch is older: its first frame goes first";
    EXPECT_EQ(first->second.frame, 0);
    auto second = f.jobs.leaseNext(b);
    ASSERT_TRUE(second);
    EXPECT_EQ(second->second.id, preview.id) << "the batch holds a lease, the preview none: the preview goes next";
    // Then the batch's frames in order.
    auto third = f.jobs.leaseNext(b);
    ASSERT_TRUE(third);
    EXPECT_EQ(third->second.frame, 1);
}

TEST(FairScheduling, HigherPriorityAlwaysGoesFirst) {
    Farm f("fair-priority");
    f.batch(5, 10);
    const JobRecord low = f.job(0, "low");
    const std::string w = f.worker();
    for (int i = 0; i < 5; ++i) {
        auto l = f.jobs.leaseNext(w);
        ASSERT_TRUE(l);
        EXPECT_EQ(l->second.priority, 10) << "the priority-10 batch holds leases, yet beats the lone priority-0 job";
    }
    EXPECT_EQ(f.jobs.leaseNext(w)->second.id, low.id);
    f.batch(5, 10);
    const JobRecord urgent = f.job(50, "urgent");
    EXPECT_EQ(f.jobs.leaseNext(w)->second.id, urgent.id) << "the newest job, but the highest priority";
    EXPECT_EQ(f.jobs.leaseNext(w)->second.priority, 10);
}

TEST(FairScheduling, EqualEverythingGoesOldestFirst) {
    Farm f("fair-age");
    std::vector<std::string> ids;
    for (int i = 0; i < 4; ++i) {
        ids.push_back(f.job(0, "j" + std::to_string(i)).id);
        f.clock.advanceMs(10);
    }
    const std::string w = f.worker();
    for (const auto& id : ids) EXPECT_EQ(f.jobs.leaseNext(w)->second.id, id);
}

TEST(FairScheduling, TwoBatchesShareTheWorkers) {
    Farm f("fair-batches");
    const BatchRecord a = f.batch(10), b = f.batch(10);
    const std::string w = f.worker();
    std::map<std::string, int> active;
    for (int i = 0; i < 6; ++i) ++active[f.jobs.leaseNext(w)->second.batchId];
    EXPECT_EQ(active[a.id], 3);
    EXPECT_EQ(active[b.id], 3) << "leases alternate between batches of equal priority";
}

TEST(FairScheduling, LeaseQueryWithAHundredThousandQueuedJobs) {
    Farm f("fair-100k");
    // Two real batches, then 100k queued rows added straight in SQL (the state
    // machine's one-transaction-per-job inserts would take the test's whole budget):
    // 49 500 frames in each batch and 1 000 lone jobs, all at one priority, plus
    // 20 000 finished jobs of an old batch that the lease query must not walk.
    NewBatch small;
    small.sceneId = kScene;
    small.frames.push_back({{{"passes", 1}}, 1});
    const std::string a = f.jobs.createBatch(small).first.id, b = f.jobs.createBatch(small).first.id,
                      old = f.jobs.createBatch(small).first.id;
    const auto fillStart = std::chrono::steady_clock::now();
    {
        Transaction t(f.db);
        f.db.execute(
            "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 120000) "
            "INSERT INTO jobs(id, seq, scene_id, name, priority, settings, state, passes_total, created_ms, "
            "updated_ms, batch_id, frame, labels) "
            "SELECT printf('job_%016x', i + 1000), i + 1000, ?, 'bulk', 0, '{\"passes\":1}', "
            "CASE WHEN i <= 20000 THEN 'done' ELSE 'queued' END, 1, i, i, "
            "CASE WHEN i <= 20000 THEN ? WHEN i <= 69500 THEN ? WHEN i <= 119000 THEN ? ELSE NULL END, i, '{}' "
            "FROM n",
            {kScene, old, a, b});
        // The batches' kept sums, as the state machine would have kept them.
        f.db.execute("UPDATE batches SET "
                     "n_queued = (SELECT COUNT(*) FROM jobs WHERE batch_id = batches.id AND state = 'queued'), "
                     "n_done = (SELECT COUNT(*) FROM jobs WHERE batch_id = batches.id AND state = 'done'), "
                     "passes_done = (SELECT COUNT(*) FROM jobs WHERE batch_id = batches.id AND state = 'done'), "
                     "passes_total = (SELECT COUNT(*) FROM jobs WHERE batch_id = batches.id)");
        t.commit();
    }
    std::printf("[ bench    ] filled 120k jobs in %.0f ms\n",
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - fillStart).count());
    ASSERT_GE(f.jobs.countByState()[JobState::kQueued], 100'000);
    const std::string w = f.worker();
    const int leases = 200;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < leases; ++i) ASSERT_TRUE(f.jobs.leaseNext(w));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // A measurement, not an assertion (speed is measured, never asserted).
    std::printf("[ bench    ] leaseNext with 100k queued jobs (2 batches, 1000 lone jobs): %.3f ms per lease "
                "(%d leases, one transaction each)\n",
                ms / leases, leases);
    EXPECT_EQ(f.jobs.countByState()[JobState::kLeased], leases);
    // Lone jobs always win over a batch holding a lease (their group has none), so the
    // leases above were mostly theirs; without them every lease is a batch frame's,
    // whose state change also sums up its 49 500-job batch for the progress event.
    f.db.execute("UPDATE jobs SET state = 'cancelled' WHERE batch_id IS NULL AND state = 'queued'");
    const auto batchStart = std::chrono::steady_clock::now();
    for (int i = 0; i < 50; ++i) ASSERT_TRUE(f.jobs.leaseNext(w)->second.batchId.size());
    const double batchMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - batchStart).count();
    std::printf("[ bench    ] leaseNext of a frame of a 49 500-job batch: %.3f ms per lease (50 leases)\n",
                batchMs / 50);
}

}  // namespace
}  // namespace pf::server
