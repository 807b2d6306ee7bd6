// Worker tokens reach only what their leases need (issue 16), against the real server
// on loopback with two worker groups: route by route, a worker of another group gets
// exactly the 404 of a lease that does not exist, while a second token of the holder's
// group is let through; a scene file is a worker's only while its group holds a live
// lease on a job of it. Revoking a group (admin only) refuses its tokens at once,
// requeues its leases without counting a failure, and outlives a restart.
#include <gtest/gtest.h>

#include <set>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/checkpoint.h"
#include "api/tile_set.h"
#include "server.h"
#include "support/http_client.h"
#include "support/server_config.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

const std::string kAlice = "scope-alice", kAdmin = "scope-admin";
const std::string kGpu = "scope-gpu-1", kGpuSpare = "scope-gpu-2", kCpu = "scope-cpu";

ServerConfig config(const std::filesystem::path& dir, std::vector<ServerConfig::WorkerToken> workers = {}) {
    ServerConfig c = test::serverConfig(dir, kAlice, kCpu);
    c.clientTokens = {{"alice", kAlice}};
    c.adminToken = kAdmin;
    c.workerTokens = workers.empty()
                         ? std::vector<ServerConfig::WorkerToken>{{"gpu", kGpu}, {"gpu", kGpuSpare}, {"cpu", kCpu}}
                         : workers;
    c.leaseMs = 60'000;  // nothing expires by itself here: a requeue is the revocation's
    c.previewMinIntervalMs = 0;
    c.threads = 8;
    return c;
}

std::string statusAndCode(const httplib::Result& r) {
    if (!r) return "no answer";
    const nlohmann::json j = test::body(r);
    const bool error = r->status >= 400 && j.is_object() && j.contains("error");
    return std::to_string(r->status) + (error ? " " + j["error"].value("code", "") : "");
}

std::string registerWorker(httplib::Client& w, const std::string& name) {
    auto r = w.Post("/api/v1/workers", nlohmann::json{{"name", name}}.dump(), "application/json");
    EXPECT_EQ(statusAndCode(r), "201");
    return test::body(r).value("id", "");
}

httplib::Result requestLease(httplib::Client& w, const std::string& workerId) {
    return w.Post("/api/v1/leases", nlohmann::json{{"worker", workerId}, {"waitSeconds", 2}}.dump(),
                  "application/json");
}

// The job's settings: 33 x 25, four passes, no photons (nothing renders here).
const nlohmann::json kSettings = {{"width", 33}, {"height", 25}, {"passes", 4}, {"photons", 0}};

std::string tileSet() {
    std::string body = api::encodeTileHeader({33, 25, 16, 1, 1, 0});
    body += api::encodeTileRecordHeader(0, 0, 16, 16);
    body += std::string(api::tileDataBytes(16, 16), '\0');
    return body;
}

std::string checkpoint() {
    const std::vector<float> sum(33 * 25 * 3, 0.5f);
    return api::encodeCheckpoint(33, 25, 1, 0.1f, sum, sum);
}

const std::string kPng = std::string("\x89PNG\r\n\x1a\n", 8) + "not really";

// One worker route on a lease: how to call it, and what its holder gets.
struct LeaseRoute {
    std::string method, suffix, body, type;
    int holderStatus;  // 0: not called by the holder (it would end the lease)
};

httplib::Result call(httplib::Client& c, const LeaseRoute& r, const std::string& lease) {
    const std::string path = "/api/v1/leases/" + lease + "/" + r.suffix;
    if (r.method == "GET") return c.Get(path);
    if (r.method == "PUT" && r.suffix == "result") {
        httplib::MultipartFormDataItems parts = {
            {"exr", std::string("\x76\x2f\x31\x01", 4) + "exr", "r.exr", "image/x-exr"},
            {"png", kPng, "r.png", "image/png"}};
        return c.Put(path, parts);
    }
    if (r.method == "PUT") return c.Put(path, r.body, r.type);
    return c.Post(path, r.body, r.type);
}

TEST(WorkerScope, AWorkerReachesOnlyItsGroupsLeasesAndTheirScenes) {
    const auto dir = test::scratchDir("worker_scope_routes");
    SystemClock clock;
    Server server(config(dir), clock);
    server.start();
    auto alice = test::client(server.url(), kAlice);
    auto gpu = test::client(server.url(), kGpu), gpuSpare = test::client(server.url(), kGpuSpare),
         cpu = test::client(server.url(), kCpu);
    const std::string scene = test::uploadGlb(*alice, "cornell_box.glb");
    auto other = alice->Post("/api/v1/scenes", test::readText(test::sourceDir() / "tests/fuzz/corpus/feature_mix.glb"),
                             "model/gltf-binary");
    const std::string otherScene = test::body(other).value("id", "");
    ASSERT_FALSE(otherScene.empty()) << (other ? other->body : "no answer");
    const std::string job = test::submit(*alice, scene, kSettings);

    // Before any lease no worker sees a scene.
    const std::string sceneFile = "/api/v1/scenes/" + scene + "/file";
    EXPECT_EQ(statusAndCode(gpu->Get(sceneFile)), "404 not_found");

    const std::string gpuWorker = registerWorker(*gpu, "gpu-host"), cpuWorker = registerWorker(*cpu, "cpu-host");
    EXPECT_EQ(statusAndCode(requestLease(*cpu, gpuWorker)), "422 unknown_worker") << "another group's worker";
    auto leased = requestLease(*gpu, gpuWorker);
    ASSERT_EQ(statusAndCode(leased), "200");
    const std::string lease = test::body(leased)["id"];
    EXPECT_EQ(test::body(leased)["job"]["id"], job);

    // The scene of the lease: the holder's group, no one else, and no other scene.
    EXPECT_EQ(statusAndCode(gpu->Get(sceneFile)), "200");
    EXPECT_EQ(statusAndCode(gpuSpare->Get(sceneFile)), "200") << "a second token of the same group";
    EXPECT_EQ(statusAndCode(cpu->Get(sceneFile)), "404 not_found");
    EXPECT_EQ(statusAndCode(gpu->Get("/api/v1/scenes/" + otherScene + "/file")), "404 not_found");
    const nlohmann::json hidden = test::body(cpu->Get(sceneFile)),
                         missing = test::body(cpu->Get("/api/v1/scenes/" + std::string(64, 'a') + "/file"));
    EXPECT_EQ(hidden["error"]["message"], missing["error"]["message"]);

    // Every lease route, in an order the holder can follow.
    const std::vector<LeaseRoute> routes = {
        {"POST", "heartbeat", R"({"passes":1})", "application/json", 200},
        {"PUT", "preview", kPng, "image/png", 204},
        {"POST", "tiles", tileSet(), "application/octet-stream", 204},
        {"PUT", "checkpoint", checkpoint(), "application/octet-stream", 200},
        {"GET", "checkpoint", "", "", 200},
        // The interactive routes: this lease's job is not interactive, so its holder would
        // get 409 (tests/integration/interactive_test.cpp calls them as the holder).
        {"GET", "camera", "", "", 0},
        {"POST", "frame", tileSet(), "application/octet-stream", 0},
        {"POST", "pick", R"({"id":1,"hit":null})", "application/json", 0},
        {"PUT", "view", "{}", "application/json", 0},
        {"POST", "fail", R"({"message":"not mine"})", "application/json", 0},
        {"PUT", "result", "", "", 204},
    };
    const std::string noLease = "lease_" + std::string(24, '0');
    for (const auto& r : routes) {
        const std::string what = r.method + " " + r.suffix;
        const auto refused = call(*cpu, r, lease);
        EXPECT_EQ(statusAndCode(refused), "404 not_found") << what;
        EXPECT_EQ(test::body(refused), test::body(call(*cpu, r, noLease))) << what << ": as for no lease at all";
        if (r.holderStatus) {
            EXPECT_EQ(statusAndCode(call(r.suffix == "tiles" ? *gpuSpare : *gpu, r, lease)),
                      std::to_string(r.holderStatus))
                << what;
        }
    }
    EXPECT_EQ(test::jobState(*alice, job), "done");
    EXPECT_EQ(statusAndCode(gpu->Get(sceneFile)), "404 not_found") << "the lease ended";

    // Each lease route of the server is in the table above.
    std::set<std::string> tested;
    for (const auto& r : routes) tested.insert(r.method + " /api/v1/leases/{id}/" + r.suffix);
    for (const auto& route : server.routes()) {
        if (route.find("/api/v1/leases/{id}") != std::string::npos) {
            EXPECT_TRUE(tested.count(route)) << route << " untested";
        }
    }
}

TEST(WorkerScope, RevokingAGroupRequeuesItsLeasesAtOnceAndOutlivesARestart) {
    const auto dir = test::scratchDir("worker_scope_revoke");
    std::string gpuJob, cpuJob;
    {
        SystemClock clock;
        Server server(config(dir), clock);
        server.start();
        auto alice = test::client(server.url(), kAlice), admin = test::client(server.url(), kAdmin);
        auto gpu = test::client(server.url(), kGpu), cpu = test::client(server.url(), kCpu);
        const std::string scene = test::uploadGlb(*alice, "cornell_box.glb");
        gpuJob = test::submit(*alice, scene, kSettings);
        cpuJob = test::submit(*alice, scene, kSettings);
        const std::string gpuWorker = registerWorker(*gpu, "gpu-host"), cpuWorker = registerWorker(*cpu, "cpu-host");
        auto gpuLease = requestLease(*gpu, gpuWorker);
        ASSERT_EQ(statusAndCode(gpuLease), "200");
        ASSERT_EQ(test::body(gpuLease)["job"]["id"], gpuJob);
        const std::string lease = test::body(gpuLease)["id"];
        ASSERT_EQ(
            statusAndCode(gpu->Post("/api/v1/leases/" + lease + "/heartbeat", R"({"passes":2})", "application/json")),
            "200");
        ASSERT_EQ(statusAndCode(requestLease(*cpu, cpuWorker)), "200");
        EXPECT_EQ(test::jobState(*alice, gpuJob), "running");

        // Only the admin revokes, and only a group that exists.
        const std::string revoke = "/api/v1/worker-tokens/gpu/revoke";
        EXPECT_EQ(statusAndCode(alice->Post(revoke, "", "application/json")), "403 forbidden");
        EXPECT_EQ(statusAndCode(gpu->Post(revoke, "", "application/json")), "403 forbidden");
        EXPECT_EQ(statusAndCode(admin->Post("/api/v1/worker-tokens/nobody/revoke", "", "application/json")),
                  "404 not_found");
        auto revoked = admin->Post(revoke, "", "application/json");
        ASSERT_EQ(statusAndCode(revoked), "200");
        EXPECT_EQ(test::body(revoked)["requeuedJobs"], 1);
        EXPECT_EQ(test::body(revoked)["group"], (nlohmann::json{{"name", "gpu"}, {"tokens", 2}, {"revokedTokens", 2}}));

        // At once: the job is queued again, no failure counted; the group's tokens are refused.
        const nlohmann::json requeued = test::getJob(*alice, gpuJob);
        EXPECT_EQ(requeued["state"], "queued");
        EXPECT_EQ(requeued.value("failures", -1), 0);
        EXPECT_EQ(test::jobState(*alice, cpuJob), "leased") << "another group's lease is untouched";
        auto refused = gpu->Post("/api/v1/leases/" + lease + "/heartbeat", R"({"passes":3})", "application/json");
        EXPECT_EQ(statusAndCode(refused), "401 unauthorized");
        EXPECT_EQ(test::body(refused)["error"]["message"], "the worker token was revoked");
        EXPECT_EQ(statusAndCode(test::client(server.url(), kGpuSpare)->Get("/api/v1/scenes/" + scene + "/file")),
                  "401 unauthorized");
        // The requeued job goes to the next worker that asks.
        auto next = requestLease(*cpu, cpuWorker);
        ASSERT_EQ(statusAndCode(next), "200");
        EXPECT_EQ(test::body(next)["job"]["id"], gpuJob);
        EXPECT_EQ(statusAndCode(admin->Post(revoke, "", "application/json")), "200") << "again: harmless";
        auto groups = test::body(admin->Get("/api/v1/worker-tokens"));
        EXPECT_EQ(groups["groups"].size(), 2u) << groups.dump();
    }
    {
        // A restart with the same tokens keeps the group revoked.
        SystemClock clock;
        Server server(config(dir), clock);
        server.start();
        EXPECT_EQ(statusAndCode(test::client(server.url(), kGpu)->Post("/api/v1/workers", R"({"name":"again"})",
                                                                        "application/json")),
                  "401 unauthorized");
        EXPECT_EQ(statusAndCode(test::client(server.url(), kCpu)->Post("/api/v1/workers", R"({"name":"again"})",
                                                                        "application/json")),
                  "201");
    }
    {
        // A new token for the group works.
        SystemClock clock;
        Server server(config(dir, {{"gpu", "scope-gpu-3"}, {"cpu", kCpu}}), clock);
        server.start();
        EXPECT_EQ(statusAndCode(test::client(server.url(), "scope-gpu-3")->Post("/api/v1/workers", R"({"name":"new"})",
                                                                                 "application/json")),
                  "201");
        auto groups = test::body(test::client(server.url(), kAdmin)->Get("/api/v1/worker-tokens"));
        EXPECT_EQ(groups["groups"][1], (nlohmann::json{{"name", "gpu"}, {"tokens", 1}, {"revokedTokens", 0}}));
    }
}

}  // namespace
}  // namespace pf::server
