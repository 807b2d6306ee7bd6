// The batch, label and worker-rotation API over real HTTP: the server in-process on
// loopback with a real SQLite store and real uploaded glTF scenes; no worker process
// (no GL needed): the worker API is driven directly with a worker token.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server.h"
#include "support/multi_camera_glb.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

const std::string kClientToken = "client-secret", kWorkerToken = "worker-secret";

struct Api {
    explicit Api(const std::string& name, int maxFrames = 10000) {
        ServerConfig c;
        c.dataDir = test::scratchDir(name) / "data";
        c.port = 0;
        c.clientTokens = {{"default", kClientToken}};
        c.workerTokens = {{"default", kWorkerToken}};
        c.maxBatchFrames = maxFrames;
        c.threads = 4;
        c.workerFailureLimit = 3;
        c.quarantineMs = 600'000;
        server = std::make_unique<Server>(c, clock);
        server->start();
        client = std::make_unique<httplib::Client>(server->url());
        client->set_bearer_token_auth(kClientToken.c_str());
        worker = std::make_unique<httplib::Client>(server->url());
        worker->set_bearer_token_auth(kWorkerToken.c_str());
        auto r = client->Post("/api/v1/scenes", test::multiCameraGlb(3), "application/octet-stream");
        EXPECT_TRUE(r && r->status == 201) << (r ? r->body : "no answer");
        scene = nlohmann::json::parse(r->body)["id"];
        EXPECT_EQ(nlohmann::json::parse(r->body)["cameras"], 3);
    }
    httplib::Result post(const std::string& path, const nlohmann::json& body, const std::string& key = "") {
        httplib::Headers h;
        if (!key.empty()) h.emplace("Idempotency-Key", key);
        return client->Post(path, h, body.dump(), "application/json");
    }
    nlohmann::json batchBody(const nlohmann::json& frames) {
        return {{"scene", scene},
                {"settings", {{"width", 16}, {"height", 12}, {"passes", 2}, {"photons", 500}}},
                {"priority", 3},
                {"name", "turntable"},
                {"labels", {{"project", "demo"}, {"shot", "010"}}},
                {"frames", frames}};
    }
    static nlohmann::json json(const httplib::Result& r) { return nlohmann::json::parse(r->body); }
    static std::string code(const httplib::Result& r) { return json(r)["error"]["code"]; }

    SystemClock clock;
    std::unique_ptr<Server> server;
    std::unique_ptr<httplib::Client> client, worker;
    std::string scene;
};

TEST(BatchApi, EveryCameraBecomesAJob) {
    Api api("batch-api-cameras");
    auto r = api.post("/api/v1/batches", api.batchBody({{"cameras", "all"}}));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
    const nlohmann::json b = Api::json(r);
    EXPECT_EQ(b["frames"], 3);
    EXPECT_EQ(b["state"], "queued");
    EXPECT_EQ(b["priority"], 3);
    EXPECT_EQ(b["name"], "turntable");
    EXPECT_EQ(b["labels"]["shot"], "010");
    EXPECT_EQ(b["counts"]["queued"], 3);
    EXPECT_EQ(b["passesTotal"], 6);
    ASSERT_EQ(b["jobs"].size(), 3u);
    EXPECT_TRUE(b["createdAt"].is_number());
    for (int i = 0; i < 3; ++i) {
        auto j = api.client->Get("/api/v1/jobs/" + b["jobs"][i].get<std::string>());
        ASSERT_EQ(j->status, 200);
        const nlohmann::json job = Api::json(j);
        EXPECT_EQ(job["settings"]["camera"], i);
        EXPECT_EQ(job["settings"]["width"], 16);
        EXPECT_EQ(job["batch"], b["id"]);
        EXPECT_EQ(job["frame"], i);
        EXPECT_EQ(job["priority"], 3);
        EXPECT_EQ(job["labels"]["project"], "demo");
    }
    // A camera list, repeats allowed.
    r = api.post("/api/v1/batches", api.batchBody({{"cameras", {2, 0, 2}}}));
    ASSERT_EQ(r->status, 201) << r->body;
    auto jobs = Api::json(r)["jobs"];
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/jobs/" + jobs[0].get<std::string>()))["settings"]["camera"], 2);
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/jobs/" + jobs[1].get<std::string>()))["settings"]["camera"], 0);

    // Listing, newest first, without the job lists; pagination.
    auto list = api.client->Get("/api/v1/batches?limit=1");
    ASSERT_EQ(list->status, 200);
    EXPECT_EQ(Api::json(list)["batches"].size(), 1u);
    EXPECT_EQ(Api::json(list)["nextOffset"], 1);
    EXPECT_EQ(Api::json(list)["batches"][0]["frames"], 3);
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/batches?offset=1"))["batches"][0]["id"], b["id"]);
}

TEST(BatchApi, BadFramesAreRefusedByName) {
    Api api("batch-api-bad", 5);
    auto r = api.post("/api/v1/batches", api.batchBody({{"cameras", {0, 3}}}));
    EXPECT_EQ(r->status, 422);
    EXPECT_EQ(Api::code(r), "unknown_camera");
    EXPECT_EQ(Api::json(r)["error"]["details"]["pointer"], "/frames/cameras/1");
    r = api.post("/api/v1/batches", api.batchBody({{"cameras", {0, 0, 0, 0, 0, 0}}}));
    EXPECT_EQ(r->status, 422);
    EXPECT_EQ(Api::code(r), "too_many_frames");
    r = api.post("/api/v1/batches", api.batchBody({{"cameras", nlohmann::json::array()}}));
    EXPECT_EQ(r->status, 422);
    r = api.post("/api/v1/batches", api.batchBody({{"cameras", "all"}, {"transforms", nlohmann::json::array()}}));
    EXPECT_EQ(r->status, 400);
    EXPECT_EQ(Api::code(r), "invalid_frames");
    r = api.post("/api/v1/batches", api.batchBody({{"cameras", {"0"}}}));
    EXPECT_EQ(r->status, 400);
    r = api.post("/api/v1/batches", api.batchBody({{"transforms", {{1, 2, 3}}}}));
    EXPECT_EQ(r->status, 400);
    EXPECT_EQ(Api::json(r)["error"]["details"]["pointer"], "/frames/transforms/0");
    r = api.post("/api/v1/batches", api.batchBody({{"animation", {{"start", 0}, {"end", 100}, {"fps", 24}}}}));
    EXPECT_EQ(r->status, 422) << "2401 frames over a limit of 5";
    r = api.post("/api/v1/batches", api.batchBody({{"animation", {{"start", 1}, {"end", 0}, {"fps", 24}}}}));
    EXPECT_EQ(r->status, 422);
    nlohmann::json body = api.batchBody({{"cameras", "all"}});
    body.erase("frames");
    EXPECT_EQ(api.post("/api/v1/batches", body)->status, 400);
    body = api.batchBody({{"cameras", "all"}});
    body["settings"]["width"] = -4;
    r = api.post("/api/v1/batches", body);
    EXPECT_EQ(r->status, 422);
    EXPECT_EQ(Api::json(r)["error"]["details"]["pointer"], "/settings/width");
    body = api.batchBody({{"cameras", "all"}});
    body["scene"] = std::string(64, 'f');
    EXPECT_EQ(api.post("/api/v1/batches", body)->status, 422);
    body = api.batchBody({{"cameras", "all"}});
    body["extra"] = 1;
    EXPECT_EQ(Api::code(api.post("/api/v1/batches", body)), "unknown_field");
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/batches"))["batches"].size(), 0u) << "nothing was queued";
}

TEST(BatchApi, TransformsBecomeCameraTransforms) {
    Api api("batch-api-transforms");
    const nlohmann::json a = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 3.9, 1};
    const nlohmann::json b = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 1, 3.9, 1};
    auto r = api.post("/api/v1/batches", api.batchBody({{"transforms", {a, b}}}));
    ASSERT_EQ(r->status, 201) << r->body;
    auto jobs = Api::json(r)["jobs"];
    ASSERT_EQ(jobs.size(), 2u);
    const nlohmann::json second = Api::json(api.client->Get("/api/v1/jobs/" + jobs[1].get<std::string>()));
    ASSERT_EQ(second["settings"]["cameraTransform"].size(), 16u);
    EXPECT_DOUBLE_EQ(second["settings"]["cameraTransform"][12].get<double>(), 0.5);
}

TEST(BatchApi, AnimationFramesGetTheirTimes) {
    Api api("batch-api-animation");
    // scenes/animated_box.gltf (one 2 s animation) with its .bin, as the browser sends a folder.
    const auto dir = test::sourceDir() / "scenes";
    auto read = [](const std::filesystem::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    auto up = api.client->Post("/api/v1/scenes", httplib::MultipartFormDataItems{
                                                     {"file", read(dir / "animated_box.gltf"), "animated_box.gltf", ""},
                                                     {"file", read(dir / "animated_box.bin"), "animated_box.bin", ""}});
    ASSERT_TRUE(up && (up->status == 201 || up->status == 200)) << (up ? up->body : "no answer");
    nlohmann::json body = api.batchBody({{"animation", {{"start", 0.0}, {"end", 1.0}, {"fps", 4}, {"index", -1}}}});
    body["scene"] = Api::json(up)["id"];
    auto r = api.post("/api/v1/batches", body);
    ASSERT_EQ(r->status, 201) << r->body;
    auto jobs = Api::json(r)["jobs"];
    ASSERT_EQ(jobs.size(), 5u) << "0, 0.25, 0.5, 0.75, 1";
    for (int i = 0; i < 5; ++i) {
        const nlohmann::json job = Api::json(api.client->Get("/api/v1/jobs/" + jobs[i].get<std::string>()));
        EXPECT_DOUBLE_EQ(job["settings"]["time"].get<double>(), 0.25 * i);
        EXPECT_EQ(job["settings"]["animation"], -1);
    }

    // Without start and end: the animation's own span, 0 … 2 s at 2 fps.
    body["frames"] = {{"animation", {{"fps", 2}}}};
    r = api.post("/api/v1/batches", body);
    ASSERT_EQ(r->status, 201) << r->body;
    EXPECT_EQ(Api::json(r)["jobs"].size(), 5u) << "0, 0.5, 1, 1.5, 2";

    // An index beyond the scene's animations, or a scene without any: 422.
    body["frames"] = {{"animation", {{"fps", 2}, {"index", 1}}}};
    EXPECT_EQ(Api::code(api.post("/api/v1/batches", body)), "unknown_animation");
    body["scene"] = api.scene;  // three cameras, no animation
    EXPECT_EQ(Api::code(api.post("/api/v1/batches", body)), "no_animations");
}

TEST(BatchApi, IdempotencyCancelDeleteResultsAndFilters) {
    Api api("batch-api-lifecycle");
    auto a = api.post("/api/v1/batches", api.batchBody({{"cameras", "all"}}), "batch-key");
    auto b = api.post("/api/v1/batches", api.batchBody({{"cameras", "all"}}), "batch-key");
    ASSERT_EQ(a->status, 201);
    ASSERT_EQ(b->status, 200) << "the same key answers the same batch";
    EXPECT_EQ(b->get_header_value("Idempotent-Replayed"), "true");
    const std::string id = Api::json(a)["id"];
    EXPECT_EQ(Api::json(b)["id"], id);

    // A lone job with labels; filters by batch, label and state.
    auto job =
        api.post("/api/v1/jobs", {{"scene", api.scene}, {"settings", {{"passes", 1}}}, {"labels", {{"shot", "020"}}}});
    ASSERT_EQ(job->status, 201) << job->body;
    EXPECT_EQ(Api::json(job)["labels"]["shot"], "020");
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/jobs?batch=" + id))["jobs"].size(), 3u);
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/jobs?label=shot=020"))["jobs"].size(), 1u);
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/jobs?label=shot=010&label=project=demo&state=queued"))["jobs"].size(),
              3u);
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/jobs?label=shot=010&state=done"))["jobs"].size(), 0u);
    EXPECT_EQ(api.client->Get("/api/v1/jobs?label=noequals")->status, 400);
    EXPECT_EQ(api.client->Get("/api/v1/jobs?batch=nope")->status, 400);

    // Label limits.
    nlohmann::json many = nlohmann::json::object();
    for (int i = 0; i < 33; ++i) many["k" + std::to_string(i)] = "v";
    EXPECT_EQ(api.post("/api/v1/jobs", {{"scene", api.scene}, {"labels", many}})->status, 422);
    EXPECT_EQ(api.post("/api/v1/jobs", {{"scene", api.scene}, {"labels", {{"bad key", "v"}}}})->status, 422);
    EXPECT_EQ(api.post("/api/v1/jobs", {{"scene", api.scene}, {"labels", {{"k", std::string(257, 'x')}}}})->status,
              422);
    EXPECT_EQ(api.post("/api/v1/jobs", {{"scene", api.scene}, {"labels", {{"k", 1}}}})->status, 400);
    EXPECT_EQ(api.post("/api/v1/jobs", {{"scene", api.scene}, {"labels", "k=v"}})->status, 400);

    // Results before anything finished: a listing of nulls and an empty, valid zip.
    auto results = api.client->Get("/api/v1/batches/" + id + "/results");
    ASSERT_EQ(results->status, 200);
    EXPECT_EQ(Api::json(results)["frames"].size(), 3u);
    EXPECT_EQ(Api::json(results)["frames"][2]["name"], "frame-00002.exr");
    EXPECT_TRUE(Api::json(results)["frames"][0]["resultExr"].is_null());
    auto zip = api.client->Get("/api/v1/batches/" + id + "/results.zip");
    ASSERT_EQ(zip->status, 200);
    EXPECT_EQ(zip->get_header_value("Content-Type"), "application/zip");
    EXPECT_EQ(zip->body.size(), 22u);
    EXPECT_EQ(zip->body.compare(0, 4, "PK\x05\x06"), 0);

    auto cancel = api.client->Post("/api/v1/batches/" + id + "/cancel");
    ASSERT_EQ(cancel->status, 200);
    EXPECT_EQ(Api::json(cancel)["state"], "cancelled");
    EXPECT_EQ(Api::json(cancel)["counts"]["cancelled"], 3);
    EXPECT_EQ(api.client->Post("/api/v1/batches/" + id + "/cancel")->status, 409);
    EXPECT_EQ(api.client->Delete("/api/v1/batches/" + id)->status, 204);
    EXPECT_EQ(api.client->Get("/api/v1/batches/" + id)->status, 404);
    EXPECT_EQ(api.client->Get("/api/v1/jobs?batch=" + id)->status, 200);
    EXPECT_EQ(Api::json(api.client->Get("/api/v1/jobs?batch=" + id))["jobs"].size(), 0u);
    EXPECT_EQ(api.client->Get("/api/v1/batches/batch_0123456789abcdef/events")->status, 404);
    EXPECT_EQ(api.client->Get("/api/v1/batches/../etc")->status, 404);
    EXPECT_EQ(api.worker->Get("/api/v1/batches")->status, 403) << "a worker token cannot read batches";
}

TEST(WorkerRotation, ThreeFailedLeasesQuarantineAWorkerUntilEnabled) {
    Api api("worker-rotation");
    auto reg = api.worker->Post("/api/v1/workers", nlohmann::json{{"name", "flaky"}}.dump(), "application/json");
    ASSERT_EQ(reg->status, 201);
    const std::string worker = Api::json(reg)["id"];
    for (int i = 0; i < 4; ++i) ASSERT_EQ(api.post("/api/v1/jobs", {{"scene", api.scene}})->status, 201);
    const std::string leaseBody = nlohmann::json{{"worker", worker}}.dump();
    for (int i = 0; i < 3; ++i) {
        auto lease = api.worker->Post("/api/v1/leases", leaseBody, "application/json");
        ASSERT_EQ(lease->status, 200) << lease->body;
        const std::string leaseId = Api::json(lease)["id"];
        ASSERT_EQ(api.worker->Post("/api/v1/leases/" + leaseId + "/fail", R"({"message":"GL_OUT_OF_MEMORY"})",
                                   "application/json")->status, 204);
    }
    auto refused = api.worker->Post("/api/v1/leases", leaseBody, "application/json");
    ASSERT_EQ(refused->status, 403);
    EXPECT_EQ(Api::code(refused), "worker_quarantined");
    EXPECT_GT(Api::json(refused)["error"]["details"]["until"].get<int64_t>(), api.clock.nowMs() + 590'000);
    EXPECT_FALSE(refused->get_header_value("Retry-After").empty());

    auto workers = api.client->Get("/api/v1/workers");
    ASSERT_EQ(workers->status, 200);
    const nlohmann::json w = Api::json(workers)["workers"][0];
    EXPECT_EQ(w["id"], worker);
    EXPECT_EQ(w["state"], "quarantined");
    EXPECT_EQ(w["failures"], 3);
    EXPECT_EQ(w["consecutiveFailures"], 3);
    EXPECT_TRUE(w["quarantinedUntil"].is_number());

    EXPECT_EQ(api.worker->Post("/api/v1/workers/" + worker + "/enable")->status, 403) << "clients enable, not workers";
    EXPECT_EQ(api.client->Post("/api/v1/workers/wkr_0000000000000000/enable")->status, 404);
    auto enabled = api.client->Post("/api/v1/workers/" + worker + "/enable");
    ASSERT_EQ(enabled->status, 200);
    EXPECT_EQ(Api::json(enabled)["state"], "active");
    EXPECT_EQ(Api::json(enabled)["consecutiveFailures"], 0);
    EXPECT_EQ(api.worker->Post("/api/v1/leases", leaseBody, "application/json")->status, 200);
}

}  // namespace
}  // namespace pf::server
