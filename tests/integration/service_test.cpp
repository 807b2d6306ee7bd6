// The render service end to end: the real server (in-process on port 0, or as a child
// process where it must be killed), real SQLite in a scratch directory, and real
// workers as child processes of the built photonfarm binary. Images are tiny and
// photon counts small so the suite stays fast on llvmpipe.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "server.h"
#include "support/child_process.h"
#include "support/event_stream.h"
#include "support/http_client.h"
#include "support/image_compare.h"
#include "support/server_config.h"
#include "support/test_paths.h"
#include "support/worker_process.h"

namespace pf::server {
namespace {

using namespace std::chrono_literals;
const std::string kClientToken = "client-secret", kWorkerToken = "worker-secret";
const std::string kBin = std::string(PHOTONFARM_BINARY_DIR);

using test::Child;
using test::getJob;
using test::jobState;
using test::readText;
using test::relativeDifference;
using test::SseEvent;
using test::submit;
using test::tinySettings;
using test::waitFor;

// Leases live 2 s here: expiry and re-leasing within a test's time.
ServerConfig testConfig(const std::filesystem::path& dir) {
    return test::serverConfig(dir, kClientToken, kWorkerToken,
                              {.leaseMs = 2000, .previewMinIntervalMs = 100, .threads = 8});
}

std::unique_ptr<Child> startWorker(const std::string& url, const std::filesystem::path& dir, const std::string& name,
                                   const std::vector<std::string>& extra = {}) {
    return test::startWorker(url, dir, name, kWorkerToken, extra);
}

// The same settings rendered directly by `photonfarm render`.
Image cliRender(const std::filesystem::path& dir, const std::string& scene, const nlohmann::json& settings) {
    std::ofstream(dir / "settings.json") << settings.dump();
    const std::string cmd = kBin + "/worker/photonfarm render " + test::scenePath(scene).string() + " -o " +
                            (dir / "cli.exr").string() + " --settings " + (dir / "settings.json").string() +
                            " --quiet > " + (dir / "cli.log").string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << readText(dir / "cli.log");
    return readImage(dir / "cli.exr");
}

Image downloadResult(httplib::Client& c, const std::filesystem::path& dir, const std::string& job) {
    auto r = c.Get(("/api/v1/jobs/" + job + "/result.exr").c_str());
    EXPECT_TRUE(r && r->status == 200);
    std::ofstream(dir / "service.exr", std::ios::binary) << (r ? r->body : "");
    return readImage(dir / "service.exr");
}

TEST(Service, SubmitWatchEventsAndGetTheCliImage) {
    auto dir = test::scratchDir("service_submit");
    SystemClock clock;
    Server server(testConfig(dir), clock);
    server.start();
    auto c = test::client(server.url(), kClientToken);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    const nlohmann::json settings = tinySettings(6);
    const std::string job = submit(*c, scene, settings);
    auto worker = startWorker(server.url(), dir, "w1");

    const auto events = test::readJobEvents(*c, job);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back().type, "state");
    EXPECT_EQ(events.back().data["state"], "done") << worker->log();
    std::vector<std::string> states;
    int progress = 0, tiles = 0;
    for (const auto& e : events) {
        if (e.type == "state") states.push_back(e.data["state"]);
        progress += e.type == "progress";
        tiles += e.type == "tile";
    }
    EXPECT_EQ(states, (std::vector<std::string>{"queued", "leased", "running", "done"}));
    EXPECT_EQ(progress, 6);
    EXPECT_GE(tiles, 1);
    // Last-Event-ID resumes after the given event.
    const auto tail = test::readJobEvents(*c, job, events[events.size() - 2].id);
    ASSERT_EQ(tail.size(), 1u);
    EXPECT_EQ(tail[0].id, events.back().id);

    const nlohmann::json j = getJob(*c, job);
    EXPECT_EQ(j["passes"], 6);
    EXPECT_TRUE(j["errorEstimate"].is_number());
    EXPECT_FALSE(j["worker"].is_null());
    EXPECT_TRUE(c->Get(("/api/v1/jobs/" + job + "/result.png").c_str())->status == 200);
    EXPECT_TRUE(c->Get(("/api/v1/jobs/" + job + "/preview.png").c_str())->status == 200);
    EXPECT_LT(relativeDifference(downloadResult(*c, dir, job), cliRender(dir, "cornell_box.glb", settings)), 1e-4);
    auto metrics = c->Get("/metrics");
    EXPECT_NE(metrics->body.find("photonfarm_jobs{state=\"done\"} 1"), std::string::npos) << metrics->body;
    worker->terminate();
}

TEST(Service, KilledWorkersJobFinishesOnAnotherFromItsCheckpoint) {
    auto dir = test::scratchDir("service_kill_worker");
    SystemClock clock;
    Server server(testConfig(dir), clock);
    server.start();
    auto c = test::client(server.url(), kClientToken);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    // Direct light only: the engine resumes those exactly (photon-map radii are not in
    // a checkpoint yet, so a resumed photon render is close but not identical).
    nlohmann::json settings = tinySettings(40);
    settings["photons"] = 0;
    const std::string job = submit(*c, scene, settings);

    auto first = startWorker(server.url(), dir, "first", {"--checkpoint-every", "0"});
    ASSERT_TRUE(waitFor([&] { return getJob(*c, job).value("checkpointPasses", 0) >= 3; }, 60s)) << first->log();
    first->kill9();
    ASSERT_NE(jobState(*c, job), "done") << "the job finished before the worker was killed";
    auto second = startWorker(server.url(), dir, "second", {"--checkpoint-every", "0"});
    ASSERT_TRUE(waitFor([&] { return jobState(*c, job) == "done"; }, 90s)) << second->log();

    // The second lease started from the checkpoint: its first pass is not pass 1.
    const auto events = test::readJobEvents(*c, job);
    std::string firstLease;
    std::optional<SseEvent> resumed;
    for (const auto& e : events) {
        if (e.type != "progress") continue;
        if (firstLease.empty()) firstLease = e.data["lease"];
        if (e.data["lease"] != firstLease && !resumed) resumed = e;
    }
    ASSERT_TRUE(resumed) << "no progress from a second lease";
    EXPECT_GE(resumed->data["startPass"].get<int>(), 3);
    EXPECT_EQ(resumed->data["passes"].get<int>(), resumed->data["startPass"].get<int>() + 1);
    EXPECT_NE(second->log().find("resuming from pass"), std::string::npos) << second->log();
    EXPECT_EQ(getJob(*c, job)["passes"], 40);
    // Resuming draws the same random numbers: the image is the uninterrupted one.
    EXPECT_LT(relativeDifference(downloadResult(*c, dir, job), cliRender(dir, "cornell_box.glb", settings)), 1e-4);
}

TEST(Service, CancelStopsTheWorkerWithinAPass) {
    auto dir = test::scratchDir("service_cancel");
    SystemClock clock;
    Server server(testConfig(dir), clock);
    server.start();
    auto c = test::client(server.url(), kClientToken);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    const std::string job = submit(*c, scene, tinySettings(100000));
    auto worker = startWorker(server.url(), dir, "w");
    ASSERT_TRUE(waitFor([&] { return getJob(*c, job).value("passes", 0) >= 2; }, 60s)) << worker->log();
    auto r = c->Post(("/api/v1/jobs/" + job + "/cancel").c_str(), "", "application/json");
    ASSERT_EQ(r->status, 200);
    EXPECT_EQ(nlohmann::json::parse(r->body)["state"], "cancelled");
    EXPECT_TRUE(waitFor([&] { return worker->log().find("stopped (cancelled)") != std::string::npos; }, 10s))
        << worker->log();
    EXPECT_EQ(c->Post(("/api/v1/jobs/" + job + "/cancel").c_str(), "", "application/json")->status, 409);
    // The worker is free again: it takes and finishes the next job.
    const std::string next = submit(*c, scene, tinySettings(2));
    EXPECT_TRUE(waitFor([&] { return jobState(*c, next) == "done"; }, 30s)) << worker->log();
    EXPECT_EQ(c->Delete(("/api/v1/jobs/" + job).c_str())->status, 204);
    EXPECT_EQ(c->Get(("/api/v1/jobs/" + job).c_str())->status, 404);
}

// A job that needs more device memory than the workers have (--device-memory-mb) is
// refused at submission, from the scene record's counts and the settings, naming the
// part and the setting that shrinks it; a smaller one on the same scene is queued.
TEST(Service, AJobTooBigForTheWorkersDeviceMemoryIsRefusedWith422) {
    auto dir = test::scratchDir("service_device_memory");
    SystemClock clock;
    ServerConfig config = testConfig(dir);
    config.deviceMemoryBytes = size_t(256) << 20;
    Server server(config, clock);
    server.start();
    auto c = test::client(server.url(), kClientToken);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    const std::string big = R"(","settings":{"width":4096,"height":4096,"photons":100000,"estimator":"progressive"}})";
    auto r = c->Post("/api/v1/jobs", R"({"scene":")" + scene + big, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << r->body;
    const auto body = nlohmann::json::parse(r->body);
    EXPECT_EQ(body["error"]["code"], "limit_exceeded");
    const std::string message = body["error"]["message"];
    EXPECT_NE(message.find("the image buffers 640 MiB (a smaller --width/--height)"), std::string::npos) << message;
    EXPECT_NE(message.find("more than the 256 MiB this server's workers have"), std::string::npos) << message;
    const std::string tiny = R"(","settings":{"width":64,"height":48,"photons":10000}})";
    auto small = c->Post("/api/v1/jobs", R"({"scene":")" + scene + tiny, "application/json");
    ASSERT_TRUE(small);
    EXPECT_EQ(small->status, 201) << small->body;
}

TEST(Service, BadInputGetsAClear4xxAndTheServerKeepsServing) {
    auto dir = test::scratchDir("service_bad_input");
    SystemClock clock;
    Server server(testConfig(dir), clock);
    server.start();
    auto c = test::client(server.url(), kClientToken);
    auto expectError = [](const httplib::Result& r, int status, const std::string& code) {
        ASSERT_TRUE(r) << "no answer";
        EXPECT_EQ(r->status, status) << r->body;
        auto body = nlohmann::json::parse(r->body, nullptr, false);
        ASSERT_TRUE(body.is_object()) << r->body;
        EXPECT_EQ(body["error"]["code"], code) << r->body;
        EXPECT_FALSE(body["error"]["message"].get<std::string>().empty());
    };
    // Scenes: garbage, truncated, a huge declared length, a traversal URI, too large.
    expectError(c->Post("/api/v1/scenes", "this is not a glb at all", "model/gltf-binary"), 422, "invalid_scene");
    const std::string glb = readText(test::scenePath("cornell_box.glb"));
    expectError(c->Post("/api/v1/scenes", glb.substr(0, glb.size() / 2), "model/gltf-binary"), 422, "invalid_scene");
    std::string huge = glb;
    const uint32_t length = 0xfffffff0u;
    std::memcpy(huge.data() + 8, &length, 4);
    expectError(c->Post("/api/v1/scenes", huge, "model/gltf-binary"), 422, "invalid_scene");
    const std::string traversal =
        R"({"asset":{"version":"2.0"},"buffers":[{"uri":"../../../../etc/passwd","byteLength":16}],)"
        R"("bufferViews":[{"buffer":0,"byteLength":16}],"scenes":[{"nodes":[]}],"scene":0})";
    expectError(c->Post("/api/v1/scenes", traversal, "model/gltf+json"), 422, "invalid_scene");
    auto tooLarge = c->Post("/api/v1/scenes", std::string(2 << 20, 'x'), "model/gltf-binary");
    ASSERT_TRUE(tooLarge);
    EXPECT_EQ(tooLarge->status, 413);

    // Jobs: non-JSON, unknown fields, wrong types, NaN, negative and absurd numbers.
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    auto post = [&](const std::string& body) { return c->Post("/api/v1/jobs", body, "application/json"); };
    expectError(post("{not json"), 400, "invalid_json");
    expectError(post("[1,2]"), 400, "invalid_json");
    expectError(post(R"({"scene":")" + scene + R"(","colour":"red"})"), 400, "unknown_field");
    expectError(post(R"({"scene":")" + scene + R"(","settings":{"widht":32}})"), 400, "invalid_settings");
    expectError(post(R"({"scene":")" + scene + R"(","settings":{"width":"32"}})"), 400, "invalid_settings");
    expectError(post(R"({"scene":")" + scene + R"(","settings":{"exposure":NaN}})"), 400, "invalid_json");
    expectError(post(R"({"scene":")" + scene + R"(","settings":{"width":-5}})"), 422, "out_of_range");
    expectError(post(R"({"scene":")" + scene + R"(","settings":{"photons":1e300}})"), 422, "out_of_range");
    expectError(post(R"({"scene":")" + scene + R"(","settings":{"width":16000,"height":16000}})"), 422,
                "limit_exceeded");
    expectError(post(R"({"scene":")" + scene + R"(","priority":"high"})"), 400, "wrong_type");
    expectError(post(R"({"scene":"../../etc/passwd"})"), 422, "unknown_scene");
    expectError(c->Get("/api/v1/jobs/..%2F..%2Fetc%2Fpasswd"), 404, "not_found");
    expectError(c->Get("/api/v1/jobs?limit=0"), 400, "invalid_parameter");
    expectError(c->Get("/api/v1/jobs?state=sleeping"), 400, "invalid_parameter");

    // Tokens: none or unknown 401, the wrong kind 403; health is open.
    expectError(test::client(server.url(), "")->Get("/api/v1/jobs"), 401, "unauthorized");
    expectError(test::client(server.url(), "guess")->Get("/api/v1/jobs"), 401, "unauthorized");
    expectError(test::client(server.url(), kWorkerToken)->Get("/api/v1/jobs"), 403, "forbidden");
    expectError(c->Post("/api/v1/workers", R"({"name":"x"})", "application/json"), 403, "forbidden");

    // Idempotency: a retried submission answers the same job.
    httplib::Headers key = {{"Idempotency-Key", "retry-me"}};
    const std::string body = nlohmann::json{{"scene", scene}, {"settings", tinySettings(1)}}.dump();
    auto a = c->Post("/api/v1/jobs", key, body, "application/json");
    auto b = c->Post("/api/v1/jobs", key, body, "application/json");
    EXPECT_EQ(a->status, 201);
    EXPECT_EQ(b->status, 200);
    EXPECT_EQ(nlohmann::json::parse(a->body)["id"], nlohmann::json::parse(b->body)["id"]);
    EXPECT_EQ(nlohmann::json::parse(c->Get("/api/v1/jobs")->body)["jobs"].size(), 1u);

    EXPECT_EQ(c->Get("/healthz")->status, 200);
    EXPECT_EQ(c->Get("/readyz")->status, 200);
    // Nothing was written outside the data directory's own folders.
    for (const auto& entry : std::filesystem::directory_iterator(dir / "data")) {
        const std::string name = entry.path().filename().string();
        EXPECT_TRUE(name == "scenes" || name == "jobs" || name.rfind("photonfarm.db", 0) == 0) << name;
    }
}

TEST(Service, WorkerApiLongPollsLimitsPreviewsAndRefusesDeadLeases) {
    auto dir = test::scratchDir("service_worker_api");
    SystemClock clock;
    ServerConfig config = testConfig(dir);
    config.previewMinIntervalMs = 5000;
    Server server(config, clock);
    server.start();
    auto c = test::client(server.url(), kClientToken);
    auto w = test::client(server.url(), kWorkerToken);
    auto reg =
        w->Post("/api/v1/workers", R"({"name":"api","eglDevice":"device:0","glRenderer":"llvmpipe","software":true})",
                "application/json");
    ASSERT_EQ(reg->status, 201) << reg->body;
    const std::string worker = nlohmann::json::parse(reg->body)["id"];
    const std::string leaseBody = nlohmann::json{{"worker", worker}, {"waitSeconds", 0}}.dump();
    EXPECT_EQ(w->Post("/api/v1/leases", leaseBody, "application/json")->status, 204);

    // A long poll answers as soon as a job arrives.
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    std::thread later([&] {
        std::this_thread::sleep_for(300ms);
        submit(*c, scene, tinySettings(4));
    });
    const auto t0 = std::chrono::steady_clock::now();
    auto leased = w->Post("/api/v1/leases", nlohmann::json{{"worker", worker}, {"waitSeconds", 10}}.dump(),
                          "application/json");
    later.join();
    ASSERT_EQ(leased->status, 200) << leased->body;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
    const nlohmann::json lease = nlohmann::json::parse(leased->body);
    EXPECT_TRUE(lease["checkpoint"].is_null());
    const std::string base = "/api/v1/leases/" + std::string(lease["id"]);

    EXPECT_EQ(
        w->Post((base + "/heartbeat").c_str(), R"({"passes":1,"errorEstimate":null})", "application/json")->status,
        200);
    const std::string png = readText(test::sourceDir() / "scenes" / "textured_plane_checker.png");
    EXPECT_EQ(w->Put((base + "/preview").c_str(), png, "image/png")->status, 204);
    auto fast = w->Put((base + "/preview").c_str(), png, "image/png");
    EXPECT_EQ(fast->status, 429);
    EXPECT_FALSE(fast->get_header_value("Retry-After").empty());
    EXPECT_EQ(w->Put((base + "/preview").c_str(), "not a png", "image/png")->status, 400);
    EXPECT_EQ(w->Put((base + "/checkpoint").c_str(), "PFCK short", "application/octet-stream")->status, 422);
    EXPECT_EQ(w->Post((base + "/heartbeat").c_str(), R"({"passes":1,"extra":1})", "application/json")->status, 400);
    EXPECT_EQ(w->Post("/api/v1/leases/lease_000000000000000000000000/heartbeat", "{}", "application/json")->status,
              404);

    // Silence past the lease's expiry: 410, and the job is queued again for the next lease.
    std::this_thread::sleep_for(std::chrono::milliseconds(config.leaseMs + 300));
    EXPECT_EQ(w->Post((base + "/heartbeat").c_str(), R"({"passes":2})", "application/json")->status, 410);
    auto again = w->Post("/api/v1/leases", leaseBody, "application/json");
    ASSERT_EQ(again->status, 200);
    EXPECT_NE(nlohmann::json::parse(again->body)["id"], lease["id"]);
    EXPECT_EQ(getJob(*c, lease["job"]["id"])["failures"], 1);
}

TEST(Service, KilledServerRestartsWithEveryJobAndFinishesThem) {
    auto dir = test::scratchDir("service_kill_server");
    auto startServer = [&](const std::string& port) {
        std::filesystem::remove(dir / "port");
        return std::make_unique<Child>(
            std::vector<std::string>{kBin + "/server/photonfarm-server", "--data", (dir / "data").string(), "--port",
                                     port, "--port-file", (dir / "port").string(), "--client-token", kClientToken,
                                     "--worker-token", kWorkerToken, "--lease-seconds", "3",
                                     "--sweep-interval-ms", "100", "--preview-interval-ms", "100"},
            dir / ("server-" + port + ".log"));
    };
    auto server = startServer("0");
    ASSERT_TRUE(waitFor([&] { return std::filesystem::exists(dir / "port"); }, 10s)) << server->log();
    const std::string port = std::to_string(std::stoi(readText(dir / "port")));
    const std::string url = "http://127.0.0.1:" + port;
    auto c = test::client(url, kClientToken);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    const std::string running = submit(*c, scene, tinySettings(60));
    const std::string waiting = submit(*c, scene, tinySettings(3));
    auto worker = startWorker(url, dir, "w", {"--checkpoint-every", "0"});
    ASSERT_TRUE(waitFor([&] { return getJob(*c, running).value("passes", 0) >= 3; }, 60s)) << worker->log();

    server->kill9();
    EXPECT_FALSE(c->Get("/healthz"));
    std::this_thread::sleep_for(300ms);
    server = startServer(port);
    ASSERT_TRUE(waitFor([&] { return std::filesystem::exists(dir / "port"); }, 10s)) << server->log();
    c = test::client(url, kClientToken);
    const auto jobs = nlohmann::json::parse(c->Get("/api/v1/jobs")->body)["jobs"];
    EXPECT_EQ(jobs.size(), 2u) << "every job is still there, none duplicated";
    EXPECT_TRUE(waitFor([&] { return jobState(*c, running) == "done" && jobState(*c, waiting) == "done"; }, 90s))
        << worker->log() << server->log();
    EXPECT_EQ(getJob(*c, running)["passes"], 60);
    EXPECT_EQ(c->Get(("/api/v1/jobs/" + running + "/result.exr").c_str())->status, 200);
    EXPECT_EQ(nlohmann::json::parse(c->Get("/api/v1/jobs")->body)["jobs"].size(), 2u);
    EXPECT_EQ(server->terminate(), 0) << "SIGTERM stops the server cleanly";
}

}  // namespace
}  // namespace pf::server
