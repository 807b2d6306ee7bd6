// Progressive tiles through the real server: a real worker (child process, llvmpipe)
// sends the tiles that changed after every pass, a client follows the `tiles` events and catches up
// with GET .../tiles?since=, and what it reassembles equals the job's result EXR to
// half precision. Then the upload's strict checks, rate limit, refusal on a lease that
// moved on, and deletion with the job, driven by hand through the worker API.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "server.h"
#include "api/tile_set.h"
#include "support/child_process.h"
#include "support/event_stream.h"
#include "support/http_client.h"
#include "support/server_config.h"
#include "support/test_paths.h"
#include "support/worker_process.h"

namespace pf::server {
namespace {

using namespace std::chrono_literals;
using test::readText;
using test::waitFor;
using api::getU32;
const std::string kClientToken = "tiles-client", kWorkerToken = "tiles-worker";

// The test server with its preview and tile interval (ms; 0: none).
ServerConfig config(const std::filesystem::path& dir, int intervalMs) {
    ServerConfig c = test::serverConfig(dir, kClientToken, kWorkerToken);
    c.previewMinIntervalMs = intervalMs;
    c.threads = 8;
    return c;
}

// A job of the Cornell box with these settings.
std::string submit(httplib::Client& c, const nlohmann::json& settings) {
    return test::submit(c, test::uploadGlb(c, "cornell_box.glb"), settings);
}

// A client's copy of the image: the tiles of each reply written into place.
struct Assembled {
    uint32_t width, height;
    std::vector<uint16_t> halfs;
    std::vector<uint8_t> covered;  // per pixel
    Assembled(uint32_t w, uint32_t h) : width(w), height(h), halfs(size_t(w) * h * 3), covered(size_t(w) * h) {}

    // Applies a GET reply; returns its header.
    api::TileSetHeader apply(const std::string& body) {
        api::TileSetHeader h;
        EXPECT_GE(body.size(), api::kTileHeaderBytes);
        h.width = getU32(body, 4);
        h.height = getU32(body, 8);
        h.tileSize = getU32(body, 12);
        h.pass = getU32(body, 16);
        h.count = getU32(body, 20);
        h.version = getU32(body, 24);
        EXPECT_EQ(h.width, width);
        EXPECT_EQ(h.height, height);
        size_t at = api::kTileHeaderBytes;
        for (uint32_t i = 0; i < h.count; ++i) {
            const uint32_t tx = getU32(body, at), ty = getU32(body, at + 4), w = getU32(body, at + 8),
                           hh = getU32(body, at + 12);
            at += 16;
            for (uint32_t y = 0; y < hh; ++y)
                for (uint32_t x = 0; x < w; ++x) {
                    const size_t pixel = size_t(ty * h.tileSize + y) * width + tx * h.tileSize + x;
                    std::memcpy(&halfs[pixel * 3], body.data() + at + (size_t(y) * w + x) * 6, 6);
                    covered[pixel] = 1;
                }
            at += api::tileDataBytes(w, hh);
        }
        EXPECT_EQ(at, body.size());
        return h;
    }
};

// Renders a 40×30 job with the server's tile interval at intervalMs, follows it as a
// client would and checks what it assembled against the result EXR.
void renderFollowAndCompare(const std::string& name, int intervalMs) {
    auto dir = test::scratchDir(name);
    SystemClock clock;
    Server server(config(dir, intervalMs), clock);
    server.start();
    auto c = test::client(server.url(), kClientToken, 60);
    auto fetcher = test::client(server.url(), kClientToken, 60);
    constexpr uint32_t kW = 40, kH = 30;  // 16-pixel tiles: 3 × 2, the last column and row partial
    const std::string job = submit(*c, {{"width", kW}, {"height", kH}, {"passes", 5}, {"photons", 2000}, {"seed", 3}});
    test::WorkerProcess worker(server.url(), dir, "tiles", kWorkerToken,
                               {"--preview-every", "0", "--tile-size", "16", "--tile-threshold", "0.2"});

    Assembled image(kW, kH);
    uint32_t have = 0, lastVersion = 0;
    std::set<uint32_t> passes;
    int tileEvents = 0;
    size_t fewest = 6;
    auto onEvent = [&](const test::SseEvent& e) {
        if (e.type != "tiles") return;
        ++tileEvents;
        const uint32_t version = e.data["version"];
        EXPECT_EQ(version, lastVersion + 1) << "one event per upload, in version order";
        lastVersion = version;
        passes.insert(uint32_t(e.data["pass"]));
        EXPECT_EQ(e.data["tileSize"], 16);
        EXPECT_EQ(e.data["width"], kW);
        EXPECT_FALSE(e.data["tiles"].empty());
        fewest = std::min(fewest, e.data["tiles"].size());
        if (version <= have) return;  // an earlier catch-up already brought it
        auto r = fetcher->Get(("/api/v1/jobs/" + job + "/tiles?since=" + std::to_string(have)).c_str());
        ASSERT_TRUE(r && r->status == 200);
        const api::TileSetHeader h = image.apply(r->body);
        EXPECT_GE(h.version, version);
        EXPECT_GE(h.count, e.data["tiles"].size());
        have = h.version;
    };
    test::readJobEvents(*c, job, 0, [&](const test::SseEvent& e) {
        onEvent(e);
        return false;  // to the end of the stream
    });
    ASSERT_GE(passes.size(), 2u) << worker.log();
    EXPECT_GE(tileEvents, 2);
    // A 0.2 threshold skips tiles once passes change little; the end sends them anyway,
    // which the comparison with the EXR below proves.
    if (intervalMs == 0) {
        EXPECT_LT(fewest, 6u) << "some upload skipped unchanged tiles";
    }
    for (uint8_t covered : image.covered) ASSERT_TRUE(covered) << "every tile was sent at least once";

    // What the client assembled is the final image to half precision (one half ulp
    // each way, as GPU rounding may differ from round-to-nearest by one).
    auto exr = c->Get(("/api/v1/jobs/" + job + "/result.exr").c_str());
    ASSERT_TRUE(exr && exr->status == 200);
    std::ofstream(dir / "result.exr", std::ios::binary) << exr->body;
    const Image result = readImage(dir / "result.exr");
    ASSERT_EQ(result.rgb.size(), image.halfs.size());
    for (size_t i = 0; i < result.rgb.size(); ++i) {
        const float want = result.rgb[i], got = api::halfToFloat(image.halfs[i]);
        ASSERT_LE(std::fabs(got - want), std::fabs(want) * 0x1p-10f + 0x1p-24f) << "value " << i;
    }
    // since=0 gives the same image in one request.
    Assembled again(kW, kH);
    const api::TileSetHeader all = again.apply(fetcher->Get(("/api/v1/jobs/" + job + "/tiles?since=0").c_str())->body);
    EXPECT_EQ(all.count, 6u);
    EXPECT_EQ(all.version, lastVersion);
    EXPECT_EQ(again.halfs, image.halfs);
}

TEST(Tiles, ArriveForSeveralPassesAndAddUpToTheResultExr) { renderFollowAndCompare("tiles_end_to_end", 0); }

// The server refuses tiles faster than every 300 ms: the worker gets 429s, sends the
// newest state later, and the last tiles still arrive.
TEST(Tiles, AddUpToTheResultExrThroughRateLimiting) { renderFollowAndCompare("tiles_rate_limited", 300); }

// A tile set for a 33×25 image of 16-pixel tiles, with the given tiles (the last one,
// (2, 1), is 1×9: 27 halfs and 2 bytes of padding).
std::string tileSet(std::vector<std::pair<uint32_t, uint32_t>> tiles, uint16_t value = 0x3c00, uint32_t pass = 1) {
    std::string body = api::encodeTileHeader({33, 25, 16, pass, uint32_t(tiles.size()), 0});
    for (auto [tx, ty] : tiles) {
        const uint32_t w = std::min(16u, 33 - tx * 16), h = std::min(16u, 25 - ty * 16);
        body += api::encodeTileRecordHeader(tx, ty, w, h);
        std::string data(api::tileDataBytes(w, h), '\0');
        for (size_t k = 0; k < size_t(w) * h * 3; ++k) std::memcpy(&data[2 * k], &value, 2);
        body += data;
    }
    return body;
}

TEST(Tiles, UploadsAreCheckedStrictlyRateLimitedAndGoWithTheJob) {
    auto dir = test::scratchDir("tiles_api");
    ManualClock clock;  // the rate limit's interval passes by hand, not by sleeping
    Server server(config(dir, 400), clock);
    server.start();
    auto c = test::client(server.url(), kClientToken, 60);
    auto w = test::client(server.url(), kWorkerToken, 60);
    const std::string job = submit(*c, {{"width", 33}, {"height", 25}, {"passes", 4}, {"photons", 0}});
    auto reg = w->Post("/api/v1/workers", R"({"name":"hand","eglDevice":"none","glRenderer":"none","software":true})",
                       "application/json");
    ASSERT_EQ(reg->status, 201);
    auto leased = w->Post("/api/v1/leases",
                          nlohmann::json{{"worker", nlohmann::json::parse(reg->body)["id"]}, {"waitSeconds", 2}}.dump(),
                          "application/json");
    ASSERT_EQ(leased->status, 200);
    const std::string tiles = "/api/v1/leases/" + std::string(nlohmann::json::parse(leased->body)["id"]) + "/tiles";
    auto post = [&](const std::string& body) {
        return w->Post(tiles.c_str(), body, "application/octet-stream")->status;
    };

    const std::string good = tileSet({{0, 0}, {2, 1}});
    ASSERT_EQ(post(good), 204);
    EXPECT_EQ(post(good), 429) << "faster than the preview interval";

    // Lies, each a 400 (or 413 for more than the image holds), whatever the rate limit.
    auto patched = [&](size_t at, uint32_t v) {
        std::string b = good;
        for (int i = 0; i < 4; ++i) b[at + i] = char((v >> (8 * i)) & 0xff);
        return b;
    };
    EXPECT_EQ(post("PFT2" + good.substr(4)), 400);
    EXPECT_EQ(post(patched(4, 34)), 400) << "width is not the job's";
    EXPECT_EQ(post(patched(12, 4)), 400) << "tile size below 8";
    EXPECT_EQ(post(patched(16, 5)), 400) << "pass beyond the job's passes";
    EXPECT_EQ(post(patched(20, 3)), 400) << "count says more records than there are";
    EXPECT_EQ(post(patched(20, 7)), 413) << "count beyond the image's 6 tiles";
    EXPECT_EQ(post(patched(24, 9)), 400) << "a version in an upload";
    EXPECT_EQ(post(patched(28, 1)), 400) << "flags";
    EXPECT_EQ(post(patched(32, 3)), 400) << "tile column outside the image";
    EXPECT_EQ(post(patched(40, 15)), 400) << "tile width not the tile's";
    EXPECT_EQ(post(good.substr(0, good.size() - 1)), 400) << "cut short";
    EXPECT_EQ(post(good + std::string(4, '\0')), 400) << "bytes after the last record";
    EXPECT_EQ(post(tileSet({{1, 0}, {1, 0}})), 400) << "a tile twice";
    EXPECT_EQ(post(tileSet({{1, 0}}, 0x7c00)), 400) << "infinity";
    EXPECT_EQ(post(tileSet({{1, 0}}, 0x7e00)), 400) << "NaN";
    std::string padded = good;
    padded.back() = 1;
    EXPECT_EQ(post(padded), 400) << "non-zero padding";
    EXPECT_EQ(post(std::string(good) + std::string(api::fullTileSetBytes(33, 25, 16), '\0')), 413);
    EXPECT_EQ(post("short"), 400);

    // A client reads everything, or what is newer than a version.
    auto get = [&](const std::string& query) { return c->Get(("/api/v1/jobs/" + job + "/tiles" + query).c_str()); };
    auto first = get("?since=0");
    ASSERT_EQ(first->status, 200);
    EXPECT_EQ(getU32(first->body, 20), 2u);
    EXPECT_EQ(getU32(first->body, 24), 1u);
    EXPECT_EQ(first->body.substr(api::kTileHeaderBytes), good.substr(api::kTileHeaderBytes))
        << "the records come back as sent";
    clock.advanceMs(450);
    ASSERT_EQ(post(tileSet({{1, 1}, {2, 1}}, 0x4000, 2)), 204);
    auto newer = get("?since=1");
    EXPECT_EQ(getU32(newer->body, 16), 2u) << "pass";
    EXPECT_EQ(getU32(newer->body, 20), 2u) << "tiles (1, 1) and (2, 1) only";
    EXPECT_EQ(getU32(newer->body, 24), 2u);
    EXPECT_EQ(getU32(get("")->body, 20), 3u) << "no since: every tile, each in its latest version";
    EXPECT_EQ(getU32(get("?since=2")->body, 20), 0u);
    EXPECT_EQ(get("?since=-1")->status, 400);
    EXPECT_EQ(get("?since=x")->status, 400);
    EXPECT_EQ(w->Get(("/api/v1/jobs/" + job + "/tiles").c_str())->status, 403) << "a worker token cannot read";
    EXPECT_EQ(c->Post(tiles.c_str(), good, "application/octet-stream")->status, 403) << "a client token cannot upload";

    // One tiles event per accepted upload.
    int events = 0;
    auto stream = c->Get(("/api/v1/jobs/" + job + "/events").c_str(), [&](const char* data, size_t n) {
        const std::string text(data, n);
        for (size_t at = text.find("event: tiles"); at != std::string::npos; at = text.find("event: tiles", at + 1))
            ++events;
        return events < 2;
    });
    EXPECT_EQ(events, 2);

    // A lease that moved on is refused; the tiles go with the job.
    ASSERT_EQ(c->Post(("/api/v1/jobs/" + job + "/cancel").c_str(), "", "application/json")->status, 200);
    clock.advanceMs(450);
    EXPECT_EQ(post(good), 409);
    const auto folder = dir / "data" / "jobs" / job / "tiles";
    EXPECT_TRUE(std::filesystem::exists(folder / "2_1.tile"));
    ASSERT_EQ(c->Delete(("/api/v1/jobs/" + job).c_str())->status, 204);
    EXPECT_FALSE(std::filesystem::exists(folder));
    EXPECT_EQ(get("?since=0")->status, 404);
}

}  // namespace
}  // namespace pf::server
