// Clients and ownership against the real server process: named client tokens (flags,
// PHOTONFARM_CLIENT_TOKENS, the single PHOTONFARM_CLIENT_TOKEN), the admin token, jobs
// and scenes visible to their owner only (404 for another client's, like a missing one),
// the per-client active-job limit (429) and the queue limit (503), both with
// Retry-After, and no token ever written to the server's log.
#include "service_harness.h"

namespace pf::test {
namespace {

const std::string kAlice = "alice-tok-91c2", kBob = "bob-tok-44e0", kCarol = "carol-tok-0b7d",
                  kDefault = "default-tok-3a9f", kAdmin = "admin-tok-d15c", kWrong = "wrong-tok-5d1e";

ServerProcess startTrustServer(const std::filesystem::path& dir, std::vector<std::string> extra = {}) {
    std::vector<std::string> flags = {"--client-token", "alice=" + kAlice, "--client-token", "bob=" + kBob,
                                      "--admin-token", kAdmin};
    flags.insert(flags.end(), extra.begin(), extra.end());
    return startServer(dir, flags,
                       {"PHOTONFARM_CLIENT_TOKENS=carol=" + kCarol, "PHOTONFARM_CLIENT_TOKEN=" + kDefault,
                        "PHOTONFARM_LOG=debug"});
}

TEST(Trust, AClientSeesAndActsOnItsOwnJobsAndScenesOnly) {
    auto dir = scratchDir("trust_owners");
    auto server = startTrustServer(dir);
    auto alice = client(server.url, kAlice), bob = client(server.url, kBob), admin = client(server.url, kAdmin);
    const std::string scene = uploadGlb(*alice, "cornell_box.glb");
    const std::string job = submit(*alice, scene, tinySettings(1000));
    EXPECT_EQ(body(alice->Get(("/api/v1/jobs/" + job).c_str()))["owner"], "alice");

    // Bob: every route about Alice's job answers as if it did not exist.
    const std::string base = "/api/v1/jobs/" + job;
    EXPECT_EQ(statusAndCode(bob->Get(base.c_str())), "404 not_found");
    EXPECT_EQ(statusAndCode(bob->Get((base + "/events").c_str())), "404 not_found");
    EXPECT_EQ(statusAndCode(bob->Get((base + "/preview.png").c_str())), "404 not_found");
    EXPECT_EQ(statusAndCode(bob->Get((base + "/result.exr").c_str())), "404 not_found");
    EXPECT_EQ(statusAndCode(bob->Post((base + "/cancel").c_str(), "", "application/json")), "404 not_found");
    EXPECT_EQ(statusAndCode(bob->Delete(base.c_str())), "404 not_found");
    const nlohmann::json hidden = body(bob->Get(base.c_str())),
                         missing = body(bob->Get("/api/v1/jobs/job_0000000000000000"));
    EXPECT_EQ(hidden["error"]["message"], missing["error"]["message"]);
    EXPECT_TRUE(body(bob->Get("/api/v1/jobs"))["jobs"].empty());
    EXPECT_EQ(statusAndCode(bob->Get(("/api/v1/scenes/" + scene).c_str())), "404 not_found");
    EXPECT_EQ(statusAndCode(bob->Get(("/api/v1/scenes/" + scene + "/file").c_str())), "404 not_found");
    EXPECT_TRUE(body(bob->Get("/api/v1/scenes"))["scenes"].empty());
    EXPECT_EQ(statusAndCode(postJob(*bob, scene, tinySettings(1))), "422 unknown_scene");
    // Uploading the same bytes makes the (stored once) scene Bob's too.
    EXPECT_EQ(uploadGlb(*bob, "cornell_box.glb"), scene);
    const std::string bobJob = submit(*bob, scene, tinySettings(1));
    EXPECT_EQ(body(bob->Get("/api/v1/jobs"))["jobs"].size(), 1u);

    // An idempotency key is per client: the same key makes each client its own job.
    httplib::Headers key = {{"Idempotency-Key", "same-key"}};
    auto a = postJob(*alice, scene, tinySettings(2), key), b = postJob(*bob, scene, tinySettings(2), key);
    EXPECT_EQ(a->status, 201);
    EXPECT_EQ(b->status, 201);
    EXPECT_NE(body(a)["id"], body(b)["id"]);
    EXPECT_EQ(postJob(*alice, scene, tinySettings(2), key)->status, 200);

    // The admin sees and acts on everyone's; the environment's clients work too.
    EXPECT_EQ(body(admin->Get("/api/v1/jobs"))["jobs"].size(), 4u);
    EXPECT_EQ(body(admin->Get(base.c_str()))["owner"], "alice");
    EXPECT_EQ(statusAndCode(admin->Post(("/api/v1/jobs/" + bobJob + "/cancel").c_str(), "", "application/json")),
              "200");
    auto carol = client(server.url, kCarol), fallback = client(server.url, kDefault);
    EXPECT_EQ(body(carol->Get(("/api/v1/jobs/" + submit(*carol, uploadGlb(*carol, "cornell_box.glb"),
                                                        tinySettings(1))).c_str()))["owner"], "carol");
    EXPECT_EQ(body(fallback->Get(("/api/v1/jobs/" + submit(*fallback, uploadGlb(*fallback, "cornell_box.glb"),
                                                           tinySettings(1))).c_str()))["owner"], "default");
    EXPECT_EQ(body(admin->Get("/api/v1/scenes"))["scenes"].size(), 1u);
    EXPECT_EQ(statusAndCode(alice->Delete(base.c_str())), "204");
    EXPECT_EQ(statusAndCode(admin->Get(base.c_str())), "404 not_found");
    // A worker token reads no client route, and no scene file without a lease on it
    // (worker_scope_test.cpp: with one).
    auto worker = client(server.url, kWorkerToken);
    EXPECT_EQ(statusAndCode(worker->Get(("/api/v1/scenes/" + scene + "/file").c_str())), "404 not_found");
    EXPECT_EQ(statusAndCode(worker->Get("/api/v1/jobs")), "403 forbidden");
}

TEST(Trust, LimitsOnActiveJobsPerClientAndQueuedJobsAnswerWithRetryAfter) {
    auto dir = scratchDir("trust_limits");
    auto server = startTrustServer(dir, {"--max-active-jobs", "3", "--max-queued-jobs", "5"});
    auto alice = client(server.url, kAlice), bob = client(server.url, kBob);
    const std::string scene = uploadGlb(*alice, "cornell_box.glb");
    uploadGlb(*bob, "cornell_box.glb");
    std::vector<std::string> jobs;
    for (int i = 0; i < 3; ++i) jobs.push_back(submit(*alice, scene, tinySettings(1)));
    auto over = postJob(*alice, scene, tinySettings(1));
    ASSERT_EQ(statusAndCode(over), "429 too_many_jobs");
    EXPECT_FALSE(over->get_header_value("Retry-After").empty());
    EXPECT_NE(over->body.find("alice"), std::string::npos) << over->body;
    // Another client is not held up by Alice's limit, but by the queue's.
    submit(*bob, scene, tinySettings(1));
    submit(*bob, scene, tinySettings(1));
    auto full = postJob(*bob, scene, tinySettings(1));
    ASSERT_EQ(statusAndCode(full), "503 queue_full");
    EXPECT_FALSE(full->get_header_value("Retry-After").empty());
    // Cancelling frees a place for Alice.
    ASSERT_EQ(alice->Post(("/api/v1/jobs/" + jobs[0] + "/cancel").c_str(), "", "application/json")->status, 200);
    EXPECT_EQ(statusAndCode(postJob(*alice, scene, tinySettings(1))), "201");
}

TEST(Trust, TokensNeverAppearInTheServersLog) {
    auto dir = scratchDir("trust_log");
    auto server = startTrustServer(dir);
    for (const std::string& token : {kAlice, kBob, kCarol, kDefault, kAdmin, kWrong, kWorkerToken}) {
        auto c = client(server.url, token);
        c->Get("/api/v1/jobs");
        c->Post("/api/v1/scenes", "garbage", "model/gltf-binary");
        c->Post("/api/v1/workers", R"({"name":"w"})", "application/json");
        c->Get(("/api/v1/jobs?token=" + token).c_str());
        httplib::Client raw(server.url);
        raw.Get("/api/v1/jobs", {{"Authorization", token}});  // no "Bearer "
        raw.Get("/api/v1/jobs", {{"Authorization", "Basic " + token}});
    }
    // A bad configuration names the client, not its token.
    Child bad({kBin + "/server/photonfarm-server", "--data", (dir / "bad").string(), "--port", "0", "--client-token",
               "alice=" + kAlice, "--client-token", "bob=" + kAlice, "--worker-token", kWorkerToken},
              dir / "bad.log");
    EXPECT_EQ(WEXITSTATUS(bad.waitExit(10s)), 2);
    EXPECT_EQ(server.child->terminate(), 0);
    const std::string log = server.log() + bad.log();
    EXPECT_NE(log.find("http: GET /api/v1/jobs"), std::string::npos) << "the debug log is on";
    for (const std::string& token : {kAlice, kBob, kCarol, kDefault, kAdmin, kWrong, kWorkerToken})
        EXPECT_EQ(log.find(token), std::string::npos) << token << " in:\n" << log;
}

}  // namespace
}  // namespace pf::test
