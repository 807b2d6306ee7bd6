// The job lifecycle's pure transitions (server/jobs/transitions.h): no SQLite, no clock.
#include <gtest/gtest.h>

#include "jobs/transitions.h"

namespace pf::server {
namespace {

TEST(Transitions, TheHappyPath) {
    EXPECT_EQ(transition(JobState::kQueued, JobEvent::kLease), JobState::kLeased);
    EXPECT_EQ(transition(JobState::kLeased, JobEvent::kFirstHeartbeat), JobState::kRunning);
    EXPECT_EQ(transition(JobState::kRunning, JobEvent::kComplete), JobState::kDone);
    EXPECT_EQ(transition(JobState::kLeased, JobEvent::kComplete), JobState::kDone) << "a one-pass job";
}

TEST(Transitions, OnlyAQueuedJobIsLeasedAndOnlyALeasedOneStartsRunning) {
    for (JobState s : api::kAllJobStates) {
        if (s != JobState::kQueued) {
            EXPECT_FALSE(transition(s, JobEvent::kLease)) << api::toString(s);
        }
        if (s != JobState::kLeased) {
            EXPECT_FALSE(transition(s, JobEvent::kFirstHeartbeat)) << api::toString(s);
        }
    }
}

TEST(Transitions, ALostLeaseRequeuesUntilTheRetryLimit) {
    EXPECT_EQ(transition(JobState::kRunning, JobEvent::kLeaseLost, 1, 3), JobState::kQueued);
    EXPECT_EQ(transition(JobState::kLeased, JobEvent::kLeaseLost, 2, 3), JobState::kQueued);
    EXPECT_EQ(transition(JobState::kRunning, JobEvent::kLeaseLost, 3, 3), JobState::kFailed);
    EXPECT_EQ(transition(JobState::kRunning, JobEvent::kLeaseLost, 1, 1), JobState::kFailed);
    for (JobState s : {JobState::kQueued, JobState::kDone, JobState::kFailed, JobState::kCancelled})
        EXPECT_FALSE(transition(s, JobEvent::kLeaseLost, 1, 3)) << api::toString(s) << " holds no lease";
}

TEST(Transitions, ARevokedWorkersJobIsRequeuedWithoutAFailure) {
    // Even at the retry limit: the operator revoked the worker, the job did nothing wrong.
    EXPECT_EQ(transition(JobState::kRunning, JobEvent::kWorkerRevoked, 3, 3), JobState::kQueued);
    EXPECT_EQ(transition(JobState::kLeased, JobEvent::kWorkerRevoked, 9, 1), JobState::kQueued);
    for (JobState s : {JobState::kQueued, JobState::kDone, JobState::kFailed, JobState::kCancelled})
        EXPECT_FALSE(transition(s, JobEvent::kWorkerRevoked)) << api::toString(s) << " holds no lease";
}

TEST(Transitions, CancelEndsAnyLiveJobAndNoFinishedOne) {
    for (JobState s : api::kAllJobStates)
        EXPECT_EQ(transition(s, JobEvent::kCancel).has_value(), !api::isFinished(s)) << api::toString(s);
    EXPECT_EQ(transition(JobState::kQueued, JobEvent::kCancel), JobState::kCancelled);
}

TEST(Transitions, FinishedIsFinal) {
    for (JobState s : {JobState::kDone, JobState::kFailed, JobState::kCancelled})
        for (JobEvent e : {JobEvent::kLease, JobEvent::kFirstHeartbeat, JobEvent::kComplete, JobEvent::kLeaseLost,
                           JobEvent::kWorkerRevoked, JobEvent::kCancel})
            EXPECT_FALSE(transition(s, e, 0, 3)) << api::toString(s);
}

TEST(Transitions, LeaseVerdicts) {
    using L = LeaseState;
    EXPECT_EQ(judgeLease(L::kActive, 2000, 1000).status, LeaseStatus::kOk);
    const LeaseVerdict ranOut = judgeLease(L::kActive, 1000, 1000);
    EXPECT_EQ(ranOut.status, LeaseStatus::kExpired);
    EXPECT_TRUE(ranOut.expireNow);
    EXPECT_EQ(judgeLease(L::kExpired, 9999, 0).status, LeaseStatus::kExpired);
    EXPECT_FALSE(judgeLease(L::kExpired, 0, 9999).expireNow) << "expired once, not twice";
    EXPECT_EQ(judgeLease(L::kCancelled, 9999, 0).status, LeaseStatus::kCancelled);
    for (L moved : {L::kDone, L::kFailed, L::kRevoked})
        EXPECT_EQ(judgeLease(moved, 9999, 0).status, LeaseStatus::kMovedOn);
}

TEST(Transitions, LeaseStateNamesRoundTrip) {
    for (LeaseState s : kAllLeaseStates) EXPECT_EQ(parseLeaseState(toString(s)), s) << toString(s);
    EXPECT_FALSE(parseLeaseState("released"));
    EXPECT_FALSE(parseLeaseState("Active"));
}

TEST(Transitions, BatchStateFromItsJobs) {
    using S = JobState;
    EXPECT_EQ(batchState({{S::kQueued, 3}}, 3), BatchState::kQueued);
    EXPECT_EQ(batchState({{S::kQueued, 2}, {S::kLeased, 1}}, 3), BatchState::kRunning);
    EXPECT_EQ(batchState({{S::kQueued, 2}, {S::kDone, 1}}, 3), BatchState::kRunning) << "one frame finished";
    EXPECT_EQ(batchState({{S::kDone, 3}}, 3), BatchState::kDone);
    EXPECT_EQ(batchState({{S::kFailed, 3}}, 3), BatchState::kFailed);
    EXPECT_EQ(batchState({{S::kCancelled, 2}}, 2), BatchState::kCancelled);
    EXPECT_EQ(batchState({{S::kDone, 1}, {S::kFailed, 1}}, 2), BatchState::kPartial);
}

TEST(Transitions, ADoneFrameCountsAllItsPasses) {
    EXPECT_EQ(countedPasses(JobState::kDone, 6, 16), 16);
    EXPECT_EQ(countedPasses(JobState::kRunning, 6, 16), 6);
}

}  // namespace
}  // namespace pf::server
