// Batches end to end: the real server (in-process on loopback, real SQLite in a
// scratch directory), real workers as child processes of the built photonfarm binary,
// real glTF files, and `photonfarm submit` as a child process too. Frames are tiny
// (16x12, one pass, 500 photons) so a hundred of them stay quick on llvmpipe.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "server.h"
#include "support/multi_camera_glb.h"
#include "support/child_process.h"
#include "support/http_client.h"
#include "support/server_config.h"
#include "support/test_paths.h"
#include "support/worker_process.h"

namespace pf::server {
namespace {

using namespace std::chrono_literals;
const std::string kClientToken = "client-secret", kWorkerToken = "worker-secret";
const std::string kBin = std::string(PHOTONFARM_BINARY_DIR) + "/worker/photonfarm";

using test::Child;
using test::getJson;
using test::readText;
using test::waitFor;

// Previews every 5 s: a batch's frames are short, its progress comes from heartbeats.
std::unique_ptr<Child> startWorker(const std::string& url, const std::filesystem::path& dir, const std::string& name) {
    return test::startWorker(url, dir, name, kWorkerToken, {"--preview-every", "5"});
}

ServerConfig testConfig(const std::filesystem::path& dir) {
    return test::serverConfig(dir, kClientToken, kWorkerToken, {.leaseMs = 10'000, .threads = 12});
}

// `photonfarm submit ...` with stdout and stderr in files; returns the exit code.
int runSubmit(const std::filesystem::path& dir, const std::string& name, const std::string& args) {
    const std::string cmd = "PHOTONFARM_CLIENT_TOKEN=" + kClientToken + " " + kBin + " submit " + args + " > " +
                            (dir / (name + ".out")).string() + " 2> " + (dir / (name + ".err")).string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::string kTiny = "--width 16 --height 12 --passes 1 --photons 500 --seed 3";

TEST(Batch, SubmitEveryCameraWaitAndDownloadEachFrame) {
    const auto dir = test::scratchDir("batch_submit_cameras");
    SystemClock clock;
    Server server(testConfig(dir), clock);
    server.start();
    const auto scene = dir / "three_cameras.glb";
    {
        const std::string glb = test::multiCameraGlb(3);
        std::ofstream(scene, std::ios::binary).write(glb.data(), std::streamsize(glb.size()));
    }
    auto w1 = startWorker(server.url(), dir, "w1");
    auto w2 = startWorker(server.url(), dir, "w2");
    const std::string common = scene.string() + " --server " + server.url() + " " + kTiny + " --label shot=010";
    const int code = runSubmit(dir, "submit", common + " --cameras all --name cams --wait --output " +
                                                  (dir / "frames").string() + " --json");
    ASSERT_EQ(code, 0) << readText(dir / "submit.err") << w1->log() << w2->log();
    const nlohmann::json out = nlohmann::json::parse(readText(dir / "submit.out"));
    const std::string batch = out["batch"];
    ASSERT_EQ(out["frames"].size(), 3u);
    std::vector<Image> images;
    for (int i = 0; i < 3; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame-%05d.exr", i);
        EXPECT_EQ(out["frames"][i]["state"], "done");
        ASSERT_TRUE(std::filesystem::exists(dir / "frames" / name)) << name;
        images.push_back(readImage(dir / "frames" / name));
        EXPECT_EQ(images.back().width, 16);
        EXPECT_EQ(images.back().height, 12);
    }
    EXPECT_NE(images[0].rgb, images[2].rgb) << "frames 0 and 2 look through different cameras";

    auto c = test::client(server.url(), kClientToken);
    const nlohmann::json b = getJson(*c, "/api/v1/batches/" + batch);
    EXPECT_EQ(b["state"], "done");
    EXPECT_EQ(b["counts"]["done"], 3);
    EXPECT_DOUBLE_EQ(b["progress"].get<double>(), 1.0);
    EXPECT_EQ(b["labels"]["shot"], "010");
    EXPECT_GT(b["elapsedSeconds"].get<double>(), 0.0);

    // The zip holds the same three files (read by an independent reader).
    auto zip = c->Get("/api/v1/batches/" + batch + "/results.zip");
    ASSERT_TRUE(zip && zip->status == 200);
    std::ofstream(dir / "results.zip", std::ios::binary).write(zip->body.data(), std::streamsize(zip->body.size()));
    const std::string check =
        "python3 -c \"import zipfile,sys; z=zipfile.ZipFile(sys.argv[1]); assert z.testzip() is None; "
        "assert z.namelist()==['frame-00000.exr','frame-00001.exr','frame-00002.exr'], z.namelist(); "
        "assert z.read('frame-00001.exr')==open(sys.argv[2],'rb').read()\" " +
        (dir / "results.zip").string() + " " + (dir / "frames" / "frame-00001.exr").string();
    EXPECT_EQ(std::system(check.c_str()), 0);

    // The same command again queues nothing new: the idempotency key is the request's.
    ASSERT_EQ(runSubmit(dir, "again", common + " --cameras all --name cams --json"), 0) << readText(dir / "again.err");
    const nlohmann::json again = nlohmann::json::parse(readText(dir / "again.out"));
    EXPECT_EQ(again["batch"], batch);
    EXPECT_EQ(again["replayed"], true);
    EXPECT_EQ(getJson(*c, "/api/v1/batches")["batches"].size(), 1u);

    // No frames flag: one job, result.exr.
    ASSERT_EQ(runSubmit(dir, "one", common + " --wait --output " + (dir / "one").string()), 0)
        << readText(dir / "one.err");
    EXPECT_EQ(readImage(dir / "one" / "result.exr").width, 16);
    EXPECT_NE(readText(dir / "one.out").find("1 of 1 frame(s) done"), std::string::npos) << readText(dir / "one.out");

    // Exit codes: a refused scene is 3, bad usage 2.
    std::ofstream(dir / "garbage.glb") << "glTF this is not";
    EXPECT_EQ(runSubmit(dir, "garbage", (dir / "garbage.glb").string() + " --server " + server.url()), 3)
        << readText(dir / "garbage.err");
    EXPECT_NE(readText(dir / "garbage.err").find("invalid_scene"), std::string::npos);
    EXPECT_EQ(runSubmit(dir, "usage",
                        scene.string() + " --server " + server.url() + " --cameras all --animation-frames 0:1:2"),
              2);
    EXPECT_EQ(runSubmit(dir, "unknown-camera", common + " --cameras 0,7"), 2) << "422 unknown_camera";
    EXPECT_NE(readText(dir / "unknown-camera.err").find("unknown_camera"), std::string::npos);
}

// An animated .gltf with its .bin, submitted by `photonfarm submit` (multipart), as the
// frames of its animation: each frame's job is loaded in its own pose by the worker, so
// frames at different times differ, and the frame at t equals a CLI render at --time t.
TEST(Batch, AnimationFramesOfAGltfWithItsFilesRenderInTheirPoses) {
    const auto dir = test::scratchDir("batch_submit_animation");
    SystemClock clock;
    Server server(testConfig(dir), clock);
    server.start();
    auto w1 = startWorker(server.url(), dir, "w1");
    const std::string scene = (test::sourceDir() / "scenes" / "animated_box.gltf").string();
    const int code =
        runSubmit(dir, "anim",
                  scene + " --server " + server.url() + " " + kTiny + " --animation-frames 0:1:2 --wait --output " +
                      (dir / "frames").string() + " --json");
    ASSERT_EQ(code, 0) << readText(dir / "anim.err") << w1->log();
    const nlohmann::json out = nlohmann::json::parse(readText(dir / "anim.out"));
    ASSERT_EQ(out["frames"].size(), 3u) << "t = 0, 0.5, 1";
    std::vector<Image> images;
    for (int i = 0; i < 3; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame-%05d.exr", i);
        EXPECT_EQ(out["frames"][i]["state"], "done");
        images.push_back(readImage(dir / "frames" / name));
    }
    EXPECT_NE(images[0].rgb, images[2].rgb) << "the box moves between t = 0 and t = 1";

    // Frame 1 (t = 0.5) against the CLI at --time 0.5 with the same settings and seed.
    const std::string cli = kBin + " render " + scene + " " + kTiny + " --time 0.5 --quiet -o " +
                            (dir / "cli.exr").string() + " > " + (dir / "cli.log").string() + " 2>&1";
    ASSERT_EQ(std::system(cli.c_str()), 0) << readText(dir / "cli.log");
    const Image direct = readImage(dir / "cli.exr");
    ASSERT_EQ(direct.rgb.size(), images[1].rgb.size());
    double worst = 0;
    for (size_t i = 0; i < direct.rgb.size(); ++i)
        worst = std::max(worst, double(std::abs(direct.rgb[i] - images[1].rgb[i])) / (std::abs(direct.rgb[i]) + 1e-2));
    EXPECT_LT(worst, 1e-3) << "the service's frame at t = 0.5 is the CLI's --time 0.5";
}

TEST(Batch, HundredFramesOverThreeWorkersEachRenderedOnceAndAPreviewIsNotStarved) {
    const auto dir = test::scratchDir("batch_hundred");
    SystemClock clock;
    Server server(testConfig(dir), clock);
    server.start();
    auto c = test::client(server.url(), kClientToken);
    auto up = c->Post("/api/v1/scenes", test::multiCameraGlb(3), "application/octet-stream");
    ASSERT_TRUE(up && up->status == 201);
    const std::string scene = nlohmann::json::parse(up->body)["id"];
    const nlohmann::json settings = {{"width", 16}, {"height", 12}, {"passes", 1}, {"photons", 500}};
    // A hundred camera transforms: frames differ by pose, as an animation's camera would.
    nlohmann::json transforms = nlohmann::json::array();
    for (int i = 0; i < 100; ++i)
        transforms.push_back({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -0.5 + 0.01 * i, 1, 3.9, 1});
    const nlohmann::json frames = {{"transforms", transforms}};
    std::printf("[ metric   ] frames kind: %s\n", frames.begin().key().c_str());
    auto created = c->Post("/api/v1/batches",
                           nlohmann::json{{"scene", scene}, {"settings", settings}, {"frames", frames}}.dump(),
                           "application/json");
    ASSERT_TRUE(created && created->status == 201) << (created ? created->body : "");
    const std::string batch = nlohmann::json::parse(created->body)["id"];
    std::vector<std::unique_ptr<Child>> workers;
    for (int i = 0; i < 3; ++i) workers.push_back(startWorker(server.url(), dir, "w" + std::to_string(i)));
    // A preview job of the same priority, submitted after the whole batch.
    std::this_thread::sleep_for(300ms);
    auto preview =
        c->Post("/api/v1/jobs", nlohmann::json{{"scene", scene}, {"settings", settings}, {"name", "preview"}}.dump(),
                "application/json");
    ASSERT_TRUE(preview && preview->status == 201);
    const std::string previewId = nlohmann::json::parse(preview->body)["id"];

    int framesDoneWhenPreviewWas = -1;
    const bool finished = waitFor(
        [&] {
            const nlohmann::json b = getJson(*c, "/api/v1/batches/" + batch);
            if (framesDoneWhenPreviewWas < 0 && getJson(*c, "/api/v1/jobs/" + previewId).value("state", "") == "done")
                framesDoneWhenPreviewWas = b["counts"]["done"];
            return b.value("state", "") == "done";
        },
        120s);
    ASSERT_TRUE(finished) << getJson(*c, "/api/v1/batches/" + batch).dump() << workers[0]->log();
    std::printf("[ metric   ] the preview job finished when %d of 100 batch frames had\n", framesDoneWhenPreviewWas);
    EXPECT_GE(framesDoneWhenPreviewWas, 0);
    EXPECT_LT(framesDoneWhenPreviewWas, 50) << "the preview finishes before most of the batch";

    // Each frame: one done event, one lease at a time, and the worker that finished it.
    std::map<std::string, int> perWorker;
    std::map<std::string, std::string> workerNames;
    const nlohmann::json registered = getJson(*c, "/api/v1/workers");
    for (const auto& w : registered["workers"])
        workerNames[w["id"].get<std::string>()] = w["name"].get<std::string>();
    const nlohmann::json b = getJson(*c, "/api/v1/batches/" + batch);
    ASSERT_EQ(b["jobs"].size(), 100u);
    int leasedTwice = 0;
    for (const auto& id : b["jobs"]) {
        const std::string job = id;
        const nlohmann::json j = getJson(*c, "/api/v1/jobs/" + job);
        EXPECT_EQ(j["state"], "done");
        ASSERT_TRUE(j["worker"].is_string()) << j.dump();
        const std::string by = j["worker"].get<std::string>();
        ASSERT_TRUE(workerNames.count(by)) << by;
        ++perWorker[workerNames[by]];
        // The stored events, read back through the job's own stream (it has ended).
        auto r = c->Get("/api/v1/jobs/" + job + "/events");
        ASSERT_TRUE(r && r->status == 200);
        int done = 0, live = 0;
        std::istringstream lines(r->body);
        std::string line;
        while (std::getline(lines, line)) {
            if (line.rfind("data: ", 0) != 0) continue;
            const nlohmann::json data = nlohmann::json::parse(line.substr(6));
            const std::string state = data.value("state", "");
            if (!data.contains("previous") && state != "queued") continue;  // progress, tile
            if (state == "leased") {
                leasedTwice += live > 0;
                live = 1;
            } else if (state == "queued" || state == "done" || state == "failed" || state == "cancelled") {
                live = 0;
            }
            done += state == "done";
        }
        EXPECT_EQ(done, 1) << job;
    }
    EXPECT_EQ(leasedTwice, 0) << "no job was leased while a lease on it was live";

    // The batch's own stream (ended: every frame is finished): a done frame event per
    // frame, each followed by progress, the last at 100 %; Last-Event-ID resumes.
    auto stream = c->Get("/api/v1/batches/" + batch + "/events");
    ASSERT_TRUE(stream && stream->status == 200);
    std::map<int, int> doneFrames;
    std::vector<std::string> ids;
    nlohmann::json lastProgress;
    {
        std::istringstream lines(stream->body);
        std::string line, type;
        while (std::getline(lines, line)) {
            if (line.rfind("id: ", 0) == 0) ids.push_back(line.substr(4));
            if (line.rfind("event: ", 0) == 0) type = line.substr(7);
            if (line.rfind("data: ", 0) != 0) continue;
            const nlohmann::json data = nlohmann::json::parse(line.substr(6));
            if (type == "frame" && data["state"] == "done") ++doneFrames[data["frame"].get<int>()];
            if (type == "progress") lastProgress = data;
        }
    }
    EXPECT_EQ(doneFrames.size(), 100u);
    for (const auto& [frame, count] : doneFrames) EXPECT_EQ(count, 1) << "frame " << frame;
    EXPECT_EQ(lastProgress["state"], "done");
    EXPECT_DOUBLE_EQ(lastProgress["progress"].get<double>(), 1.0);
    ASSERT_GE(ids.size(), 2u);
    auto tail = c->Get("/api/v1/batches/" + batch + "/events", {{"Last-Event-ID", ids[ids.size() - 2]}});
    ASSERT_TRUE(tail && tail->status == 200);
    EXPECT_EQ(tail->body.find("id: " + ids[ids.size() - 2] + "\n"), std::string::npos);
    EXPECT_NE(tail->body.find("id: " + ids.back() + "\n"), std::string::npos);
    int total = 0;
    for (const auto& [name, count] : perWorker) {
        std::printf("[ metric   ] worker %s rendered %d frame(s)\n", name.c_str(), count);
        total += count;
    }
    EXPECT_EQ(total, 100);
    EXPECT_EQ(perWorker.size(), 3u) << "every worker took part";
    // Every worker's log says each job it finished once; together, 100 frames + the preview.
    int doneLines = 0;
    for (const auto& w : workers) {
        const std::string log = w->log();
        for (size_t at = log.find(" done after "); at != std::string::npos; at = log.find(" done after ", at + 1))
            ++doneLines;
    }
    EXPECT_EQ(doneLines, 101);
}

TEST(Batch, AWorkerThatFailsEveryJobIsQuarantinedWaitsAndIsEnabledAgain) {
    const auto dir = test::scratchDir("batch_quarantine");
    SystemClock clock;
    ServerConfig config = testConfig(dir);
    config.workerFailureLimit = 3;
    config.retryLimit = 5;
    Server server(config, clock);
    server.start();
    auto c = test::client(server.url(), kClientToken);
    auto up = c->Post("/api/v1/scenes", readText(test::scenePath("cornell_box.glb")), "application/octet-stream");
    ASSERT_TRUE(up && up->status == 201);
    const std::string scene = nlohmann::json::parse(up->body)["id"];
    // Camera 7 of a one-camera scene: the worker's loader refuses it, every time.
    auto bad = c->Post("/api/v1/jobs",
                       nlohmann::json{{"scene", scene}, {"settings", {{"width", 16}, {"height", 12}, {"passes", 1},
                                                                      {"photons", 500}, {"camera", 7}}}}.dump(),
                       "application/json");
    ASSERT_TRUE(bad && bad->status == 201);
    auto worker = startWorker(server.url(), dir, "flaky");
    nlohmann::json w;
    ASSERT_TRUE(waitFor(
        [&] {
            const nlohmann::json workers = getJson(*c, "/api/v1/workers")["workers"];
            if (workers.empty()) return false;
            w = workers[0];
            return w["state"] == "quarantined";
        },
        60s))
        << worker->log();
    EXPECT_EQ(w["consecutiveFailures"], 3);
    const std::string badId = nlohmann::json::parse(bad->body)["id"];
    EXPECT_EQ(getJson(*c, "/api/v1/jobs/" + badId)["state"], "queued") << "failed 3 times of 5: waiting for a worker";
    // It says so and waits (1 s, 2 s, 4 s ...) instead of asking again and again.
    ASSERT_TRUE(waitFor([&] { return worker->log().find("quarantined") != std::string::npos; }, 10s)) << worker->log();
    std::this_thread::sleep_for(3500ms);
    const std::string log = worker->log();
    int asked = 0;
    for (size_t at = log.find("quarantined by the server"); at != std::string::npos;
         at = log.find("quarantined by the server", at + 1))
        ++asked;
    EXPECT_GE(asked, 1);
    EXPECT_LE(asked, 4) << log;

    // A good job, and a client lifts the quarantine: the same worker renders it.
    c->Post("/api/v1/jobs/" + badId + "/cancel");
    auto good = c->Post("/api/v1/jobs",
                        nlohmann::json{{"scene", scene}, {"settings", {{"width", 16}, {"height", 12}, {"passes", 1},
                                                                       {"photons", 500}}}}.dump(),
                        "application/json");
    const std::string goodId = nlohmann::json::parse(good->body)["id"];
    auto enabled = c->Post("/api/v1/workers/" + w["id"].get<std::string>() + "/enable");
    ASSERT_TRUE(enabled && enabled->status == 200);
    EXPECT_TRUE(waitFor([&] { return getJson(*c, "/api/v1/jobs/" + goodId).value("state", "") == "done"; }, 60s))
        << worker->log();
    EXPECT_EQ(getJson(*c, "/api/v1/workers")["workers"][0]["consecutiveFailures"], 0);
}

}  // namespace
}  // namespace pf::server
