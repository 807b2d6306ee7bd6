// Issue 15: interactive jobs through the real server on loopback (SQLite store, HTTP).
// With a real worker (child process, llvmpipe): the frames of a moved camera carry its
// version and refine pass by pass; moved back, the job converges to its first view's
// image; a killed worker's job is taken over by another from the last camera. Driven by
// hand through the worker API: camera updates coalesce to
// the newest, frames carry their view, picks go to the worker and back, a change of
// scene or settings is refused, interactive leases are not checkpointed, other clients
// cannot see or steer the job, it counts against the client's limit, and an idle
// client's job ends and frees its worker (also while it still polls frames).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/tile_set.h"
#include "server.h"
#include "service_harness.h"
#include "support/http_client.h"
#include "support/server_config.h"
#include "support/test_paths.h"
#include "support/worker_process.h"

namespace pf::server {
namespace {

using namespace std::chrono_literals;
using test::waitFor;
const std::string kClient = "live-client", kOther = "live-other", kWorker = "live-worker";

ServerConfig config(const std::filesystem::path& dir) {
    ServerConfig c = test::serverConfig(dir, kClient, kWorker);
    c.clientTokens.push_back({"other", kOther});
    c.threads = 16;
    return c;
}

nlohmann::json settings() { return {{"width", 48}, {"height", 36}, {"passes", 3}, {"photons", 2000}, {"seed", 5}}; }

httplib::Result createInteractive(httplib::Client& c, const std::string& scene) {
    return c.Post("/api/v1/jobs",
                  nlohmann::json{{"scene", scene}, {"settings", settings()}, {"interactive", true}}.dump(),
                  "application/json");
}

// The pose of `view` (InteractiveView) moved sideways by `shift` scene units.
nlohmann::json movedPose(const nlohmann::json& view, double shift) {
    nlohmann::json m = view["cameraTransform"];
    m[12] = m[12].get<double>() + shift;
    return m;
}

httplib::Result putCamera(httplib::Client& c, const std::string& job, const nlohmann::json& body) {
    return c.Put(("/api/v1/jobs/" + job + "/camera").c_str(), body.dump(), "application/json");
}

struct Frame {
    api::TileSetHeader header;
    std::string body;
};

std::optional<Frame> nextFrame(httplib::Client& c, const std::string& job, uint32_t after) {
    auto r = c.Get(("/api/v1/jobs/" + job + "/frame?after=" + std::to_string(after) + "&wait=10").c_str());
    if (!r || r->status != 200) return std::nullopt;
    Frame f;
    f.body = r->body;
    EXPECT_GT(f.body.size(), api::kTileHeaderBytes);
    f.header.width = api::getU32(r->body, 4);
    f.header.pass = api::getU32(r->body, 16);
    f.header.count = api::getU32(r->body, 20);
    f.header.version = api::getU32(r->body, 24);
    f.header.view = api::getU32(r->body, 28);
    return f;
}

// A frame's pixels (linear RGB, row-major), decoded from its tile records.
std::vector<float> pixelsOf(const Frame& f, uint32_t width, uint32_t height) {
    std::vector<float> rgb(size_t(width) * height * 3, -1.0f);
    api::TileSetHeader header;
    std::vector<api::TileRecord> records;
    std::string upload = f.body;
    upload.replace(24, 4, 4, '\0');  // as the worker posted it: the server numbers the frames
    const api::TileCheck check = api::checkTileSet(upload, width, height, 1u << 20, &header, &records, true);
    EXPECT_TRUE(check) << check.message;
    for (const api::TileRecord& r : records)
        for (uint32_t y = 0; y < r.h; ++y)
            for (uint32_t x = 0; x < r.w; ++x)
                for (uint32_t c = 0; c < 3; ++c) {
                    const size_t k = 3 * (size_t(y) * r.w + x) + c;
                    const auto* p = reinterpret_cast<const unsigned char*>(r.data.data() + 2 * k);
                    const size_t at = 3 * (size_t(r.ty * header.tileSize + y) * width + r.tx * header.tileSize + x) + c;
                    rgb[at] = api::halfToFloat(uint16_t(p[0] | p[1] << 8));
                }
    return rgb;
}

// Mean absolute difference of 4x4 block means over the reference's mean (as
// tests/gpu/render/interactive_camera_test.cpp measures): per-pixel eye noise mostly
// averages out, a view that looks elsewhere does not.
double blockDifference(const std::vector<float>& a, const std::vector<float>& reference, int width, int height) {
    double diff = 0, sum = 0;
    for (int by = 0; by + 4 <= height; by += 4)
        for (int bx = 0; bx + 4 <= width; bx += 4)
            for (int c = 0; c < 3; ++c) {
                double ma = 0, mr = 0;
                for (int y = by; y < by + 4; ++y)
                    for (int x = bx; x < bx + 4; ++x) {
                        ma += a[size_t(3 * (y * width + x) + c)];
                        mr += reference[size_t(3 * (y * width + x) + c)];
                    }
                diff += std::abs(ma - mr);
                sum += mr;
            }
    return diff / std::max(sum, 1e-12);
}

// Frames until one of `view` at pass `pass` (the view refined to its passes).
std::optional<Frame> frameAt(httplib::Client& c, const std::string& job, uint32_t& after, uint32_t view, uint32_t pass,
                             std::vector<std::pair<uint32_t, uint32_t>>* seen = nullptr) {
    const auto end = std::chrono::steady_clock::now() + 90s;
    while (std::chrono::steady_clock::now() < end) {
        auto f = nextFrame(c, job, after);
        if (!f) continue;
        after = f->header.version;
        if (seen) seen->push_back({f->header.view, f->header.pass});
        if (f->header.view == view && f->header.pass >= pass) return f;
    }
    return std::nullopt;
}

TEST(Interactive, MovesReachTheWorkerAndAnotherWorkerTakesOverFromTheLastCamera) {
    auto dir = test::scratchDir("interactive_worker");
    SystemClock clock;
    ServerConfig cfg = config(dir);
    cfg.leaseMs = 3000;  // a killed worker's lease expires soon
    Server server(cfg, clock);
    server.start();
    auto c = test::client(server.url(), kClient, 60);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    auto created = createInteractive(*c, scene);
    ASSERT_TRUE(created && created->status == 201) << (created ? created->body : "no answer");
    const std::string job = test::body(created)["id"];
    auto worker = test::startWorker(server.url(), dir, "first", kWorker, {"--tile-size", "16"});

    nlohmann::json view;
    ASSERT_TRUE(waitFor([&] { return !(view = test::getJob(*c, job)["view"]).is_null(); }, 60s)) << worker->log();
    uint32_t after = 0;
    auto still = frameAt(*c, job, after, 0, 3);
    ASSERT_TRUE(still) << worker->log();
    EXPECT_EQ(still->header.count, 3u * 3u);  // every 16-pixel tile of 48 x 36

    auto moved = putCamera(*c, job, {{"cameraTransform", movedPose(view, 0.15)}});
    ASSERT_TRUE(moved && moved->status == 200) << (moved ? moved->body : "");
    EXPECT_EQ(test::body(moved)["version"], 1);
    std::vector<std::pair<uint32_t, uint32_t>> seen;
    auto first = frameAt(*c, job, after, 1, 1, &seen);
    ASSERT_TRUE(first) << worker->log();
    auto refined = frameAt(*c, job, after, 1, 3, &seen);
    ASSERT_TRUE(refined);
    EXPECT_NE(refined->body.substr(api::kTileHeaderBytes), still->body.substr(api::kTileHeaderBytes))
        << "the moved view shows other pixels";
    // Frames of a view come in pass order, and never an older view after a newer one.
    for (size_t i = 1; i < seen.size(); ++i) {
        EXPECT_GE(seen[i].first, seen[i - 1].first);
        if (seen[i].first == seen[i - 1].first) {
            EXPECT_GT(seen[i].second, seen[i - 1].second);
        }
    }

    // Moved back to where the worker's view started (its pose as the job reports it),
    // the same job converges to the image of a plain render of that view: the first
    // view's, before any move. Only the photon maps differ (later photon passes), so it
    // is far nearer that image than the moved view is.
    auto back = putCamera(*c, job, {{"cameraTransform", view["cameraTransform"]}, {"yfov", view["yfov"]}});
    ASSERT_TRUE(back && back->status == 200);
    EXPECT_EQ(test::body(back)["version"], 2);
    auto movedBack = frameAt(*c, job, after, 2, 3);
    ASSERT_TRUE(movedBack) << worker->log();
    const std::vector<float> plain = pixelsOf(*still, 48, 36);
    const double backError = blockDifference(pixelsOf(*movedBack, 48, 36), plain, 48, 36);
    const double movedError = blockDifference(pixelsOf(*refined, 48, 36), plain, 48, 36);
    std::printf("moved back vs the plain first view %.4f, the moved view vs it %.4f\n", backError, movedError);
    EXPECT_LT(backError, 0.5 * movedError);

    // The worker dies; its lease expires and a second worker starts from camera 3.
    auto again = putCamera(*c, job, {{"cameraTransform", movedPose(view, -0.15)}, {"yfov", 0.6}});
    ASSERT_TRUE(again && again->status == 200);
    ASSERT_TRUE(frameAt(*c, job, after, 3, 3)) << worker->log();
    worker->kill9();
    auto second = test::startWorker(server.url(), dir, "second", kWorker, {"--tile-size", "16"});
    auto taken = frameAt(*c, job, after, 3, 3);
    ASSERT_TRUE(taken) << second->log();
    const nlohmann::json j = test::getJob(*c, job);
    EXPECT_EQ(j["state"], "running");
    EXPECT_EQ(j["camera"]["version"], 3);
    EXPECT_GE(j["failures"].get<int>(), 1) << "the first lease expired";

    // Cancelled, the job frees the worker for the next job.
    ASSERT_TRUE(c->Post(("/api/v1/jobs/" + job + "/cancel").c_str()));
    const std::string batch = test::submit(*c, scene, test::tinySettings(2));
    EXPECT_TRUE(waitFor([&] { return test::jobState(*c, batch) == "done"; }, 60s)) << second->log();
}

// The worker's side by hand: register, lease, poll the camera, post frames, answer picks.
struct HandWorker {
    std::unique_ptr<httplib::Client> http;
    std::string id, lease;
    nlohmann::json leaseJson;
    explicit HandWorker(const std::string& url) : http(test::client(url, kWorker, 30)) {
        auto r = http->Post("/api/v1/workers", R"({"name":"hand"})", "application/json");
        id = test::body(r).value("id", "");
    }
    bool take() {
        auto r =
            http->Post("/api/v1/leases", nlohmann::json{{"worker", id}, {"waitSeconds", 5}}.dump(), "application/json");
        if (!r || r->status != 200) return false;
        leaseJson = test::body(r);
        lease = leaseJson["id"];
        return true;
    }
    httplib::Result camera(int after, int wait = 0) {
        return http->Get(("/api/v1/leases/" + lease + "/camera?after=" + std::to_string(after) + "&wait=" +
                          std::to_string(wait)).c_str());
    }
    httplib::Result frame(uint32_t view, uint32_t pass) {
        std::string body =
            api::encodeTileHeader({48, 36, 48, pass, 1, 0, view}) + api::encodeTileRecordHeader(0, 0, 48, 36);
        body += std::string(api::tileDataBytes(48, 36), '\0');
        return http->Post(("/api/v1/leases/" + lease + "/frame").c_str(), body, "application/octet-stream");
    }
};

TEST(Interactive, CamerasCoalescePicksRoundTripAndOnlyTheCameraMoves) {
    auto dir = test::scratchDir("interactive_hand");
    SystemClock clock;
    Server server(config(dir), clock);
    server.start();
    auto c = test::client(server.url(), kClient, 30);
    auto other = test::client(server.url(), kOther, 30);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    const std::string job = test::body(createInteractive(*c, scene))["id"];
    ASSERT_FALSE(job.empty());
    HandWorker w(server.url());
    ASSERT_TRUE(w.take());
    ASSERT_TRUE(w.leaseJson.contains("interactive")) << w.leaseJson.dump();
    EXPECT_EQ(w.leaseJson["interactive"]["version"], 0);
    EXPECT_TRUE(w.leaseJson["checkpoint"].is_null());

    // Three moves faster than a pass: the worker's next poll sees the newest only.
    nlohmann::json pose = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 4, 1};
    for (int i = 1; i <= 3; ++i) {
        pose[12] = 0.1 * i;
        auto r = putCamera(*c, job, {{"cameraTransform", pose}});
        ASSERT_TRUE(r && r->status == 200) << (r ? r->body : "");
        EXPECT_EQ(test::body(r)["version"], i);
    }
    auto polled = w.camera(0);
    ASSERT_TRUE(polled && polled->status == 200);
    EXPECT_EQ(test::body(polled)["version"], 3);
    EXPECT_DOUBLE_EQ(test::body(polled)["cameraTransform"][12].get<double>(), 0.3);
    auto nothing = w.camera(3, 1);
    EXPECT_EQ(nothing ? nothing->status : 0, 204);
    // A long poll wakes on the move.
    auto waiting = std::async(std::launch::async, [&] { return test::body(w.camera(3, 10)); });
    std::this_thread::sleep_for(200ms);
    pose[12] = 0.4;
    ASSERT_TRUE(putCamera(*c, job, {{"cameraTransform", pose}}));
    EXPECT_EQ(waiting.get()["version"], 4);

    // Frames carry their view; a view newer than the job's camera is a lie.
    EXPECT_EQ(test::statusAndCode(w.frame(5, 1)), "422 invalid_tiles");
    auto posted = w.frame(4, 1);
    EXPECT_EQ(posted ? posted->status : 0, 204);
    auto f = nextFrame(*c, job, 0);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->header.view, 4u);
    EXPECT_EQ(f->header.version, 1u);
    auto none = c->Get(("/api/v1/jobs/" + job + "/frame?after=1&wait=0").c_str());
    EXPECT_EQ(none ? none->status : 0, 204);

    // A pick goes to the worker and its answer back to the client.
    auto picking = std::async(std::launch::async, [&] {
        return test::body(
            c->Post(("/api/v1/jobs/" + job + "/pick").c_str(), R"({"x": 24, "y": 18})", "application/json"));
    });
    nlohmann::json asked;
    // (204 until the client's pick has reached the server.)
    ASSERT_TRUE(waitFor([&] {
        auto r = w.camera(4);
        if (!r || r->status != 200) return false;
        asked = test::body(r);
        return !asked["picks"].empty();
    }, 5s));
    EXPECT_EQ(asked["picks"][0]["x"], 24.0);
    auto answered = w.http->Post(("/api/v1/leases/" + w.lease + "/pick").c_str(),
                                 nlohmann::json{{"id", asked["picks"][0]["id"]}, {"hit", {0.5, 1.0, -0.25}}}.dump(),
                                 "application/json");
    EXPECT_EQ(answered ? answered->status : 0, 204);
    EXPECT_EQ(picking.get()["hit"], nlohmann::json({0.5, 1.0, -0.25}));

    // Only the camera moves.
    EXPECT_EQ(test::statusAndCode(putCamera(*c, job, {{"scene", scene}})), "422 scene_fixed");
    EXPECT_EQ(test::statusAndCode(putCamera(*c, job, {{"settings", {{"width", 64}}}})), "422 scene_fixed");
    EXPECT_EQ(test::statusAndCode(putCamera(*c, job, {{"cameraTransform", {1, 2, 3}}})).substr(0, 1), "4");
    EXPECT_EQ(test::statusAndCode(putCamera(*c, job, {{"yfov", 7}})), "422 out_of_range");
    // Not checkpointed.
    auto checkpoint =
        w.http->Put(("/api/v1/leases/" + w.lease + "/checkpoint").c_str(), "PFCK", "application/octet-stream");
    EXPECT_EQ(test::statusAndCode(checkpoint), "409 conflict");
    // Other clients can neither see nor steer it.
    EXPECT_EQ(test::statusAndCode(other->Get(("/api/v1/jobs/" + job).c_str())), "404 not_found");
    EXPECT_EQ(test::statusAndCode(putCamera(*other, job, {{"cameraTransform", pose}})), "404 not_found");
    EXPECT_EQ(test::statusAndCode(other->Get(("/api/v1/jobs/" + job + "/frame?wait=0").c_str())), "404 not_found");
    // A batch job has no camera to move.
    const std::string plain = test::submit(*c, scene, test::tinySettings(1));
    EXPECT_EQ(test::statusAndCode(putCamera(*c, plain, {{"cameraTransform", pose}})), "409 conflict");
}

TEST(Interactive, CountsAgainstTheClientsLimitAndEndsWhenItsClientIsIdle) {
    auto dir = test::scratchDir("interactive_idle");
    SystemClock clock;
    ServerConfig cfg = config(dir);
    cfg.maxActiveJobsPerClient = 1;
    cfg.interactiveIdleMs = 1500;
    Server server(cfg, clock);
    server.start();
    auto c = test::client(server.url(), kClient, 30);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    const std::string job = test::body(createInteractive(*c, scene))["id"];
    EXPECT_EQ(test::statusAndCode(createInteractive(*c, scene)), "429 too_many_jobs");
    HandWorker w(server.url());
    ASSERT_TRUE(w.take());
    // The client polls for a while: the job lives past the timeout while it is polled
    // (the stream is open) and moved.
    for (int i = 0; i < 4; ++i) {
        c->Get(("/api/v1/jobs/" + job + "/frame?wait=0").c_str());
        putCamera(*c, job, {{"yfov", 0.7 + 0.01 * i}});
        std::this_thread::sleep_for(500ms);
    }
    EXPECT_EQ(test::jobState(*c, job), "leased");
    // Then it goes quiet: the job is cancelled and the worker's heartbeat says so.
    EXPECT_TRUE(waitFor([&] { return test::jobState(*c, job) == "cancelled"; }, 10s));
    auto hb =
        w.http->Post(("/api/v1/leases/" + w.lease + "/heartbeat").c_str(), R"({"passes": 1})", "application/json");
    EXPECT_EQ(test::body(hb).value("cancel", false), true);
    // The limit is free again.
    auto next = createInteractive(*c, scene);
    ASSERT_EQ(test::statusAndCode(next), "201");
    // A client that keeps polling its frames but never moves is idle too: polled far
    // more often than the timeout, the job still ends for want of a move.
    const std::string polled = test::body(next)["id"];
    EXPECT_TRUE(waitFor([&] {
        c->Get(("/api/v1/jobs/" + polled + "/frame?wait=0").c_str());
        return test::jobState(*c, polled) == "cancelled";
    }, 10s));
}

}  // namespace
}  // namespace pf::server
