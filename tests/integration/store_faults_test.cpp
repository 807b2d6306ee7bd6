// The store at its edges (issue 16), through the real server on loopback. A busy store
// (a second SQLite connection holds the write lock) delays an answer, or past the bound
// refuses it with 503 store_busy and Retry-After, and the retried request makes one
// job. A full disk (a small tmpfs as the data directory, filled during a job: mounting
// needs root, so the test is skipped without it) answers writes with 507 and
// Retry-After, never shows half a checkpoint, tile or result, keeps serving reads, and
// takes the same requests again by itself once space returns; a read-only remount is
// refused the same way (EROFS) and keeps the last whole file.
#include <gtest/gtest.h>

#include <sys/mount.h>

#include <cerrno>
#include <chrono>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/checkpoint.h"
#include "api/tile_set.h"
#include "job_state_machine.h"
#include "server.h"
#include "store/file_store.h"
#include "support/http_client.h"
#include "support/server_config.h"
#include "support/small_disk.h"
#include "support/sqlite_lock_holder.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

using namespace std::chrono;
const std::string kClient = "faults-client", kWorker = "faults-worker";

std::string statusAndCode(const httplib::Result& r) {
    if (!r) return "no answer";
    const nlohmann::json j = test::body(r);
    const bool error = r->status >= 400 && j.is_object() && j.contains("error");
    return std::to_string(r->status) + (error ? " " + j["error"].value("code", "") : "");
}

// A sample of /metrics, or -1 when it is missing.
double metric(httplib::Client& c, const std::string& name) {
    auto r = c.Get("/metrics");
    if (!r) return -1;
    const size_t at = r->body.find("\n" + name + " ");
    return at == std::string::npos ? -1 : std::stod(r->body.substr(at + name.size() + 2));
}

TEST(StoreFaults, ABusyStoreDelaysOrRefusesWith503AndTheRetryMakesOneJob) {
    const auto dir = test::scratchDir("store_busy_http");
    ServerConfig config = test::serverConfig(dir, kClient, kWorker);
    config.storeBusyWaitMs = 300;
    SystemClock clock;
    Server server(config, clock);
    server.start();
    auto c = test::client(server.url(), kClient);
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    const auto file = config.dataDir / "photonfarm.db";
    const httplib::Headers key = {{"Idempotency-Key", "busy-1"}};
    {
        test::SqliteLockHolder other(file);
        const auto start = steady_clock::now();
        auto refused = test::postJob(*c, scene, test::tinySettings(1), key);
        EXPECT_EQ(statusAndCode(refused), "503 store_busy");
        EXPECT_TRUE(refused && refused->get_header_value("Retry-After") == "1");
        EXPECT_LT(duration<double>(steady_clock::now() - start).count(), 5.0) << "the wait is bounded";
    }
    EXPECT_GE(metric(*c, "photonfarm_store_busy_exhausted_total"), 1);
    EXPECT_GT(metric(*c, "photonfarm_store_busy_retries_total"), 0);
    auto created = test::postJob(*c, scene, test::tinySettings(1), key);
    ASSERT_EQ(statusAndCode(created), "201") << "the refused request changed nothing";
    auto replayed = test::postJob(*c, scene, test::tinySettings(1), key);
    EXPECT_EQ(statusAndCode(replayed), "200");
    EXPECT_EQ(test::body(replayed)["id"], test::body(created)["id"]);
    {
        // Held for less than the bound: the answer waits, then comes.
        test::SqliteLockHolder other(file);
        other.releaseAfter(150ms);
        const auto start = steady_clock::now();
        EXPECT_EQ(statusAndCode(test::postJob(*c, scene, test::tinySettings(1), {{"Idempotency-Key", "busy-2"}})),
                  "201");
        EXPECT_GE(duration<double>(steady_clock::now() - start).count(), 0.1);
    }
    EXPECT_EQ(test::body(c->Get("/api/v1/jobs"))["jobs"].size(), 2u);
}

const nlohmann::json kSettings = {{"width", 33}, {"height", 25}, {"passes", 4}, {"photons", 0}};

std::string checkpoint(int passes) {
    const std::vector<float> sum(33 * 25 * 3, float(passes));
    return api::encodeCheckpoint(33, 25, passes, 0.1f, sum, sum);
}

std::string tileSet(uint32_t pass) {
    std::string body = api::encodeTileHeader({33, 25, 16, pass, 2, 0});
    for (uint32_t tx : {0u, 1u}) {
        body += api::encodeTileRecordHeader(tx, 0, 16, 16);
        body += std::string(api::tileDataBytes(16, 16), char(pass));
    }
    return body;
}

const std::string kPng = std::string("\x89PNG\r\n\x1a\n", 8) + std::string(20000, 'p');
const std::string kExr = std::string("\x76\x2f\x31\x01", 4) + std::string(40000, 'e');

httplib::Result putResult(httplib::Client& w, const std::string& lease) {
    return w.Put(
        "/api/v1/leases/" + lease + "/result",
        httplib::MultipartFormDataItems{{"exr", kExr, "r.exr", "image/x-exr"}, {"png", kPng, "r.png", "image/png"}});
}

// Files of the job's folder (recursively) whose names show a write that did not finish.
int temporaryFiles(const std::filesystem::path& folder) {
    int n = 0;
    std::error_code ec;
    for (const auto& e : std::filesystem::recursive_directory_iterator(folder, ec))
        if (e.path().filename().string().find(".tmp") != std::string::npos) ++n;
    return n;
}

TEST(StoreFaults, AFullDiskAnswers507KeepsJobsWholeServesReadsAndRecovers) {
    const auto dir = test::scratchDir("store_full_disk");
    test::SmallDisk disk(dir / "disk", 16);
    if (!disk.mounted) GTEST_SKIP() << "a full disk is a filled 16 MB tmpfs, and mounting one " << disk.why;
    ServerConfig config = test::serverConfig(dir, kClient, kWorker);
    config.dataDir = disk.dir / "data";
    config.leaseMs = 60'000;  // no lease runs out while the disk is full
    config.previewMinIntervalMs = 0;
    SystemClock clock;
    Server server(config, clock);
    server.start();
    auto c = test::client(server.url(), kClient), w = test::client(server.url(), kWorker);

    // A job under way: leased, running, one checkpoint and one tile set stored.
    const std::string scene = test::uploadGlb(*c, "cornell_box.glb");
    const std::string job = test::submit(*c, scene, kSettings);
    auto reg = w->Post("/api/v1/workers", R"({"name":"full-disk"})", "application/json");
    auto leased =
        w->Post("/api/v1/leases", nlohmann::json{{"worker", test::body(reg)["id"]}, {"waitSeconds", 2}}.dump(),
                "application/json");
    ASSERT_EQ(statusAndCode(leased), "200");
    const std::string lease = test::body(leased)["id"], base = "/api/v1/leases/" + lease;
    ASSERT_EQ(statusAndCode(w->Post(base + "/heartbeat", R"({"passes":1})", "application/json")), "200");
    ASSERT_EQ(statusAndCode(w->Put(base + "/checkpoint", checkpoint(1), "application/octet-stream")), "200");
    ASSERT_EQ(statusAndCode(w->Post(base + "/tiles", tileSet(1), "application/octet-stream")), "204");
    const std::string tilesBefore = c->Get("/api/v1/jobs/" + job + "/tiles?since=0")->body;

    ASSERT_TRUE(disk.fill());
    // Each write that needs new room is refused with 507, the error body and Retry-After.
    auto refused = [&](const httplib::Result& r, const std::string& what) {
        EXPECT_EQ(statusAndCode(r), "507 insufficient_storage") << what << ": " << (r ? r->body : "");
        EXPECT_TRUE(r && r->get_header_value("Retry-After") == "10") << what;
    };
    refused(w->Put(base + "/checkpoint", checkpoint(2), "application/octet-stream"), "checkpoint");
    refused(w->Post(base + "/tiles", tileSet(2), "application/octet-stream"), "tiles");
    refused(w->Put(base + "/preview", kPng, "image/png"), "preview");
    refused(putResult(*w, lease), "result");
    refused(c->Post("/api/v1/scenes", test::readText(test::sourceDir() / "tests/fuzz/corpus/feature_mix.glb"),
                    "model/gltf-binary"),
            "scene upload");
    // Store writes may still fit in pages SQLite already holds: either way, never a 500.
    for (int i = 0; i < 20; ++i) {
        const std::string s = statusAndCode(w->Post(base + "/heartbeat", R"({"passes":2})", "application/json"));
        EXPECT_TRUE(s == "200" || s == "507 insufficient_storage") << s;
        const std::string j = statusAndCode(test::postJob(*c, scene, kSettings, {{"Idempotency-Key", "full"}}));
        EXPECT_TRUE(j == "201" || j == "200" || j == "507 insufficient_storage") << j;
    }

    // Nothing half-written is visible, and reads are served.
    auto cp = w->Get(base + "/checkpoint");
    ASSERT_EQ(statusAndCode(cp), "200");
    EXPECT_TRUE(cp->body == checkpoint(1)) << "the last whole checkpoint";
    EXPECT_TRUE(c->Get("/api/v1/jobs/" + job + "/tiles?since=0")->body == tilesBefore) << "the tiles of pass 1, whole";
    EXPECT_EQ(statusAndCode(c->Get("/api/v1/jobs/" + job + "/result.exr")), "404 not_ready");
    EXPECT_EQ(statusAndCode(c->Get("/api/v1/jobs/" + job + "/preview.png")), "404 not_ready");
    EXPECT_EQ(test::jobState(*c, job), "running");
    EXPECT_EQ(temporaryFiles(config.dataDir / "jobs"), 0);
    EXPECT_EQ(statusAndCode(c->Get("/api/v1/jobs")), "200");
    EXPECT_EQ(statusAndCode(c->Get("/api/v1/scenes/" + scene + "/file")), "200");
    EXPECT_EQ(statusAndCode(c->Get("/readyz")), "200");
    EXPECT_GE(metric(*c, "photonfarm_store_unwritable_total"), 5);

    // Space returns: the same requests succeed, with nothing restarted.
    disk.makeRoom();
    EXPECT_EQ(statusAndCode(w->Put(base + "/checkpoint", checkpoint(2), "application/octet-stream")), "200");
    EXPECT_TRUE(w->Get(base + "/checkpoint")->body == checkpoint(2));
    EXPECT_EQ(statusAndCode(w->Post(base + "/tiles", tileSet(2), "application/octet-stream")), "204");
    EXPECT_EQ(statusAndCode(w->Post(base + "/heartbeat", R"({"passes":3})", "application/json")), "200");
    EXPECT_EQ(statusAndCode(putResult(*w, lease)), "204");
    EXPECT_EQ(test::jobState(*c, job), "done");
    EXPECT_TRUE(c->Get("/api/v1/jobs/" + job + "/result.exr")->body == kExr);
    EXPECT_EQ(statusAndCode(c->Post("/api/v1/scenes",
                                    test::readText(test::sourceDir() / "tests/fuzz/corpus/feature_mix.glb"),
                                    "model/gltf-binary")),
              "201");
    // The job's events: created, leased, running, done, each state once.
    std::vector<std::string> states;
    for (const auto& e : server.jobs().eventsAfter(job, 0))
        if (e.type == "state") states.push_back(e.data.value("state", ""));
    EXPECT_EQ(states, (std::vector<std::string>{"queued", "leased", "running", "done"}));
}

TEST(StoreFaults, AReadOnlyDataDirectoryIsUnwritableAndKeepsTheLastFile) {
    const auto dir = test::scratchDir("store_read_only");
    test::SmallDisk disk(dir / "disk", 4);
    if (!disk.mounted)
        GTEST_SKIP() << "a read-only data directory is a tmpfs remounted read-only, and mounting one " << disk.why;
    FileStore files(disk.dir / "data");
    const auto checkpoint = files.jobFile("job_0123456789abcdef", FileStore::kCheckpoint);
    files.writeAtomic(checkpoint, "first");
    ASSERT_EQ(::mount("tmpfs", disk.dir.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr), 0) << std::strerror(errno);
    try {
        files.writeAtomic(checkpoint, "second");
        ADD_FAILURE() << "wrote to a read-only disk";
    } catch (const StoreError& e) {
        EXPECT_EQ(e.errnoValue(), EROFS) << e.what();
        EXPECT_TRUE(e.unwritable()) << e.what();
    }
    EXPECT_EQ(files.read(checkpoint), "first");
    ASSERT_EQ(::mount("tmpfs", disk.dir.c_str(), "tmpfs", MS_REMOUNT, nullptr), 0) << std::strerror(errno);
    files.writeAtomic(checkpoint, "second");
    EXPECT_EQ(files.read(checkpoint), "second") << "writable again: the same write succeeds";
    // Another failure is no full disk: a folder where a file is.
    try {
        files.writeAtomic(checkpoint / "below", "x");
        ADD_FAILURE();
    } catch (const StoreError& e) {
        EXPECT_FALSE(e.unwritable()) << e.what();
    }
}

}  // namespace
}  // namespace pf::server
