// The worker's lease loop (worker/service/worker_loop.h) against a fake server, on a
// ManualClock: no processes, no sockets, no GL, no sleeping.
#include <gtest/gtest.h>

#include <deque>
#include <functional>

#include "api/paths.h"
#include "service/worker_loop.h"

namespace pf::service {
namespace {

api::Reply reply(int status, nlohmann::json body = nullptr) {
    api::Reply r;
    r.status = status;
    if (!body.is_null()) r.body = body.dump();
    return r;
}

api::Reply errorReply(int status, const char* code, nlohmann::json details = nlohmann::json::object()) {
    return reply(status, {{"error", {{"code", code}, {"message", "m"}, {"details", details}}}});
}

nlohmann::json leaseJson(const std::string& id = "lease_1") {
    api::Lease l;
    l.id = id;
    l.expiresAt = 1;
    l.ttlSeconds = 30;
    l.job = {"job_1", {{"passes", 4}}, 4};
    l.scene = {std::string(64, 'a'), "glb", api::paths::sceneFile(std::string(64, 'a'))};
    return l.toJson();
}

// Answers from scripted queues; records what was asked. A ManualClock moves on each call.
class FakeServer final : public api::WorkerApi {
public:
    explicit FakeServer(ManualClock& clock) : m_clock(clock) {}
    std::deque<api::Reply> registrations, leases, heartbeats;
    std::vector<std::string> calls;
    std::vector<std::pair<std::string, std::string>> failures;
    double callSecondsNow = 10;
    std::vector<double> callSecondsSeen;

    void setCallSeconds(double s) override { callSecondsNow = s; }
    double callSeconds() const override { return callSecondsNow; }
    api::Reply registerWorker(const api::WorkerRegistration& r) override {
        calls.push_back("register " + r.name);
        return next(registrations, reply(201, {{"id", "wkr_1"}, {"name", r.name}}));
    }
    api::Reply requestLease(const api::LeaseRequest& r) override {
        calls.push_back("lease " + r.worker);
        return next(leases, reply(204));
    }
    api::Reply get(const std::string& path) override {
        calls.push_back("get " + path);
        return reply(404);
    }
    api::Reply heartbeat(const std::string& id, const api::Heartbeat& h) override {
        calls.push_back("heartbeat " + id + " " + std::to_string(h.passes));
        callSecondsSeen.push_back(callSecondsNow);
        return next(heartbeats, reply(200, {{"cancel", false}, {"expiresAt", 1}}));
    }
    api::Reply putPreview(const std::string&, const std::string&) override { return reply(204); }
    api::Reply postTiles(const std::string&, const std::string&) override { return reply(204); }
    api::Reply putCheckpoint(const std::string&, const std::string&) override { return reply(200); }
    api::Reply putResult(const std::string&, const std::string&, const std::string&, const nlohmann::json&) override {
        return reply(204);
    }
    api::Reply fail(const std::string& id, const std::string& message) override {
        failures.emplace_back(id, message);
        return reply(204);
    }
    api::Reply getCamera(const std::string&, int, int) override { return reply(204); }
    api::Reply postFrame(const std::string&, const std::string&) override { return reply(204); }
    api::Reply postPick(const std::string&, const nlohmann::json&) override { return reply(204); }
    api::Reply putView(const std::string&, const nlohmann::json&) override { return reply(204); }

private:
    api::Reply next(std::deque<api::Reply>& q, api::Reply fallback) {
        m_clock.advanceMs(5);
        if (q.empty()) return fallback;
        api::Reply r = q.front();
        q.pop_front();
        return r;
    }
    ManualClock& m_clock;
};

// A lease runner that does what the test says.
struct ScriptedRunner final : LeaseRunner {
    std::function<void(const api::Lease&, LeaseKeeper&)> body = [](const api::Lease&, LeaseKeeper&) {};
    std::vector<std::string> ran;
    void run(const api::Lease& lease, LeaseKeeper& keeper) override {
        ran.push_back(lease.id);
        body(lease, keeper);
    }
};

struct Fixture {
    ManualClock wall{1'700'000'000'000}, steady{0};
    FakeServer server{steady};
    std::atomic<bool> stop{false};
    ScriptedRunner runner;
    int run(int maxJobs) {
        WorkerLoop loop(server, wall, steady, stop, {"http://fake", 5, maxJobs});
        const int code = loop.run({"w", "egl:0", "llvmpipe", true}, runner);
        finalState = loop.state();
        return code;
    }
    WorkerState finalState = WorkerState::kRegistering;
};

TEST(WorkerLoopTransitions, Registration) {
    LoopDelays d;
    EXPECT_EQ(next(WorkerState::kRegistering, reply(201), d, 0).next, WorkerState::kPolling);
    EXPECT_EQ(next(WorkerState::kRegistering, reply(401), d, 0).next, WorkerState::kFailed);
    EXPECT_EQ(next(WorkerState::kRegistering, reply(403), d, 0).next, WorkerState::kFailed);
    const Transition away = next(WorkerState::kRegistering, reply(0), d, 0);
    EXPECT_EQ(away.next, WorkerState::kRegistering);
    EXPECT_EQ(away.waitMs, 250);
    EXPECT_EQ(next(WorkerState::kRegistering, reply(503), d, 0).waitMs, 500) << "doubling";
    for (int i = 0; i < 10; ++i) next(WorkerState::kRegistering, reply(0), d, 0);
    EXPECT_EQ(next(WorkerState::kRegistering, reply(0), d, 0).waitMs, 10'000) << "capped";
    next(WorkerState::kRegistering, reply(201), d, 0);
    EXPECT_EQ(d.registerMs, 250) << "reset by success";
}

TEST(WorkerLoopTransitions, Polling) {
    LoopDelays d;
    EXPECT_EQ(next(WorkerState::kPolling, reply(204), d, 0).next, WorkerState::kPolling);
    EXPECT_EQ(next(WorkerState::kPolling, reply(200, leaseJson()), d, 0).next, WorkerState::kRunning);
    EXPECT_EQ(next(WorkerState::kPolling, reply(422), d, 0).next, WorkerState::kRegistering) << "the server forgot us";
    EXPECT_EQ(next(WorkerState::kPolling, reply(401), d, 0).next, WorkerState::kFailed);
    EXPECT_EQ(next(WorkerState::kPolling, errorReply(403, "forbidden"), d, 0).next, WorkerState::kFailed);
    const Transition t = next(WorkerState::kPolling, reply(500), d, 0);
    EXPECT_EQ(t.next, WorkerState::kBackingOff);
    EXPECT_EQ(t.waitMs, 250);
    EXPECT_EQ(next(WorkerState::kPolling, reply(0), d, 0).waitMs, 500);
    next(WorkerState::kPolling, reply(204), d, 0);
    EXPECT_EQ(d.backoffMs, 250) << "an answer resets the back-off";
}

TEST(WorkerLoopTransitions, QuarantineWaitsGrowButNeverPastItsEnd) {
    LoopDelays d;
    const int64_t now = 1'000'000;
    const api::Reply q = errorReply(403, "worker_quarantined", {{"until", now + 600'000}});
    std::vector<int64_t> waits;
    for (int i = 0; i < 7; ++i) {
        const Transition t = next(WorkerState::kPolling, q, d, now);
        EXPECT_EQ(t.next, WorkerState::kQuarantined);
        waits.push_back(t.waitMs);
    }
    EXPECT_EQ(waits, (std::vector<int64_t>{1000, 2000, 4000, 8000, 16000, 30000, 30000}));
    LoopDelays fresh;
    EXPECT_EQ(
        next(WorkerState::kPolling, errorReply(403, "worker_quarantined", {{"until", now + 300}}), fresh, now).waitMs,
        1000)
        << "at least a second, even when the cool-down ends sooner";
    LoopDelays late;
    late.quarantineMs = 30'000;
    EXPECT_EQ(
        next(WorkerState::kPolling, errorReply(403, "worker_quarantined", {{"until", now + 5000}}), late, now).waitMs,
        5000)
        << "no longer than the cool-down";
}

TEST(WorkerLoop, RegistersLeasesRunsAndStopsAtMaxJobs) {
    Fixture f;
    f.server.leases = {reply(204), reply(200, leaseJson("lease_a")), reply(200, leaseJson("lease_b"))};
    EXPECT_EQ(f.run(2), 0);
    EXPECT_EQ(f.finalState, WorkerState::kStopped);
    EXPECT_EQ(f.runner.ran, (std::vector<std::string>{"lease_a", "lease_b"}));
    EXPECT_EQ(f.server.calls.front(), "register w");
    EXPECT_EQ(f.server.calls[1], "lease wkr_1");
    EXPECT_EQ(f.server.callSecondsNow, 10) << "the call deadline comes back after a lease";
}

TEST(WorkerLoop, BacksOffOnTheClockAndReRegistersWhenForgotten) {
    Fixture f;
    f.server.registrations = {reply(0), reply(503)};
    f.server.leases = {reply(500), reply(422), reply(200, leaseJson())};
    EXPECT_EQ(f.run(1), 0);
    // 250 + 500 ms registering, 250 ms after the 500: all on the manual clock.
    EXPECT_GE(f.steady.nowMs(), 1000);
    int registrations = 0;
    for (const auto& c : f.server.calls) registrations += c.rfind("register", 0) == 0;
    EXPECT_EQ(registrations, 4) << "two refused, one accepted, one after the 422";
}

TEST(WorkerLoop, ARefusedTokenEndsTheLoopWithOne) {
    Fixture f;
    f.server.registrations = {reply(401)};
    EXPECT_EQ(f.run(0), 1);
    EXPECT_EQ(f.finalState, WorkerState::kFailed);
    Fixture g;
    g.server.leases = {reply(403)};
    EXPECT_EQ(g.run(0), 1);
}

TEST(WorkerLoop, AFailedJobIsReportedAndALeaseThatEndedIsNot) {
    Fixture f;
    f.server.leases = {reply(200, leaseJson("lease_a")), reply(200, leaseJson("lease_b"))};
    f.runner.body = [](const api::Lease& lease, LeaseKeeper&) {
        if (lease.id == "lease_a") throw std::runtime_error("GL exploded");
        throw LeaseEnded("cancelled", 200);
    };
    EXPECT_EQ(f.run(2), 0);
    ASSERT_EQ(f.server.failures.size(), 1u);
    EXPECT_EQ(f.server.failures[0].first, "lease_a");
    EXPECT_EQ(f.server.failures[0].second, "GL exploded");
}

TEST(WorkerLoop, ALeaseThatBreaksTheContractIsFailedNotRun) {
    Fixture f;
    nlohmann::json bad = leaseJson("lease_bad");
    bad.erase("ttlSeconds");
    f.server.leases = {reply(200, bad)};
    EXPECT_EQ(f.run(1), 0);
    EXPECT_TRUE(f.runner.ran.empty());
    ASSERT_EQ(f.server.failures.size(), 1u);
    EXPECT_EQ(f.server.failures[0].first, "lease_bad");
}

TEST(WorkerLoop, StopEndsTheLoop) {
    Fixture f;
    f.server.leases = {reply(200, leaseJson())};
    f.runner.body = [&f](const api::Lease&, LeaseKeeper&) { f.stop = true; };
    EXPECT_EQ(f.run(0), 0);
    EXPECT_EQ(f.finalState, WorkerState::kStopped);
}

TEST(LeaseKeeper, HeartbeatsUnderTheLeasesDeadline) {
    Fixture f;
    f.server.leases = {reply(200, leaseJson())};
    f.runner.body = [](const api::Lease&, LeaseKeeper& keeper) { keeper.keep({1, std::nullopt, 0.5, std::nullopt}); };
    f.run(1);
    ASSERT_EQ(f.server.callSecondsSeen.size(), 1u);
    EXPECT_DOUBLE_EQ(f.server.callSecondsSeen[0], 10.0) << "a 30 s lease: min(10, 30 / 3)";
    EXPECT_DOUBLE_EQ(callSecondsFor(3), 1.0);
    EXPECT_DOUBLE_EQ(callSecondsFor(0.3), 0.5);
}

TEST(LeaseKeeper, CancelAndAGoneLeaseEndIt) {
    ManualClock clock(0);
    FakeServer server(clock);
    std::atomic<bool> stop{false};
    LeaseKeeper keeper(server, clock, stop, "lease_1", "job_1", 30);
    server.heartbeats = {reply(200, {{"cancel", true}}), reply(410), reply(409), reply(404)};
    for (int status : {200, 410, 409, 404}) {
        try {
            keeper.keep({1, std::nullopt, std::nullopt, std::nullopt});
            ADD_FAILURE() << status;
        } catch (const LeaseEnded& e) {
            EXPECT_EQ(e.status(), status);
        }
    }
}

TEST(LeaseKeeper, ToleratesABriefOutageThenPausesThenGivesUp) {
    ManualClock clock(0);
    FakeServer server(clock);
    std::atomic<bool> stop{false};
    LeaseKeeper keeper(server, clock, stop, "lease_1", "job_1", 2.0);
    server.heartbeats = {reply(0)};
    EXPECT_EQ(keeper.keep({1, std::nullopt, 1.0, std::nullopt}).status, 0) << "within the lease: go on rendering";
    clock.advanceMs(3000);
    // Past the lease without an answer: pause and ask until the server answers.
    server.heartbeats = {reply(0), reply(0), reply(200, {{"cancel", false}, {"expiresAt", 9}})};
    EXPECT_EQ(keeper.keep({2, 0.1, 1.0, 5.0}).status, 200);
    EXPECT_EQ(server.calls.back(), "heartbeat lease_1 2");
    // Silent for longer than max(30 s, 10 leases): the lease is presumed lost.
    clock.advanceMs(3000);
    server.heartbeats.assign(1000, reply(0));
    EXPECT_THROW(keeper.keep({3, std::nullopt, std::nullopt, std::nullopt}), LeaseEnded);
    EXPECT_GE(clock.nowMs(), 30'000);
}

TEST(LeaseKeeper, StoppingWhilePausedEndsTheLease) {
    ManualClock clock(0);
    FakeServer server(clock);
    std::atomic<bool> stop{true};
    LeaseKeeper keeper(server, clock, stop, "lease_1", "job_1", 1.0);
    clock.advanceMs(5000);
    server.heartbeats = {reply(0)};
    EXPECT_THROW(keeper.keep({1, std::nullopt, std::nullopt, std::nullopt}), LeaseEnded);
}

}  // namespace
}  // namespace pf::service
