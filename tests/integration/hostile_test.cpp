// Hostile clients and races against the real server process: slow-loris connections
// (more than the server's threads) are cut while a normal client keeps getting answers;
// a draining server answers 503 with Retry-After; many lease requests racing for one
// job get exactly one lease; a deleted running job stops its worker within a pass and
// leaves no file; a huge declared body is refused from its headers; and malformed JSON
// of every kind is a clear 4xx.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <atomic>
#include <latch>
#include <mutex>

#include "service_harness.h"

namespace pf::test {
namespace {

const std::string kToken = "hostile-client-tok";

int portOf(const std::string& url) { return std::stoi(url.substr(url.rfind(':') + 1)); }

// A TCP connection to 127.0.0.1:port from the source address `from` (any 127/8
// address is this machine), so the server sees a peer other than the test's client.
int connectFrom(const char* from, int port) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in source{}, target{};
    source.sin_family = target.sin_family = AF_INET;
    inet_pton(AF_INET, from, &source.sin_addr);
    inet_pton(AF_INET, "127.0.0.1", &target.sin_addr);
    target.sin_port = htons(uint16_t(port));
    if (bind(fd, reinterpret_cast<sockaddr*>(&source), sizeof source) != 0 ||
        connect(fd, reinterpret_cast<sockaddr*>(&target), sizeof target) != 0) {
        close(fd);
        return -1;
    }
    timeval tv{0, 200000};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    return fd;
}

// Whether the server closed (or reset) the connection.
bool closedByServer(int fd) {
    char c;
    const ssize_t n = recv(fd, &c, 1, MSG_DONTWAIT);
    return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK);
}

TEST(Hostile, SlowLorisConnectionsAreCutAndANormalClientIsAnsweredMeanwhile) {
    auto dir = scratchDir("hostile_slowloris");
    auto server = startServer(dir, {"--client-token", kToken, "--threads", "8", "--max-connections-per-peer", "4",
                                    "--request-deadline", "2", "--read-timeout", "30"});
    const int port = portOf(server.url);
    // 40 connections (five times the threads), half trickling headers, half a body.
    const int kLoris = 40;
    std::vector<int> fds;
    for (int i = 0; i < kLoris; ++i) {
        const int fd = connectFrom("127.0.0.2", port);
        ASSERT_GE(fd, 0) << "connect from 127.0.0.2";
        const std::string start = i % 2 ? "POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n"
                                          "Authorization: Bearer " + kToken + "\r\n\r\n{"
                                        : "GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\n";
        send(fd, start.data(), start.size(), MSG_NOSIGNAL);
        fds.push_back(fd);
    }
    std::atomic<bool> stop{false};
    std::thread trickle([&] {
        while (!stop) {
            for (int fd : fds) send(fd, "a", 1, MSG_NOSIGNAL | MSG_DONTWAIT);
            std::this_thread::sleep_for(200ms);
        }
    });
    // While they hang: a normal client is answered within a bound, every time.
    auto c = client(server.url, kToken);
    std::chrono::milliseconds worst{0};
    const auto until = std::chrono::steady_clock::now() + 3s;
    int answered = 0;
    while (std::chrono::steady_clock::now() < until) {
        const auto t0 = std::chrono::steady_clock::now();
        auto r = c->Get("/api/v1/jobs");
        worst = std::max(worst,
                         std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0));
        ASSERT_TRUE(r) << "no answer while slow clients hang";
        EXPECT_EQ(r->status, 200);
        ++answered;
        std::this_thread::sleep_for(50ms);
    }
    std::printf("[ slowloris ] %d answers while %d slow connections hung; slowest %lld ms\n", answered, kLoris,
                static_cast<long long>(worst.count()));
    EXPECT_LT(worst, 1000ms);
    // Every slow connection is cut: over the peer cap at once, the rest by the deadline.
    EXPECT_TRUE(waitFor([&] { return std::all_of(fds.begin(), fds.end(), closedByServer); }, 6s));
    stop = true;
    trickle.join();
    for (int fd : fds) close(fd);
    EXPECT_EQ(c->Get("/healthz")->status, 200);
}

TEST(Hostile, ADrainingServerAnswers503WithRetryAfterThenExits) {
    auto dir = scratchDir("hostile_drain");
    auto server = startServer(dir, {"--client-token", kToken, "--drain-seconds", "3"});
    auto c = client(server.url, kToken);
    const std::string scene = uploadGlb(*c, "cornell_box.glb");
    const std::string job = submit(*c, scene, tinySettings(1));
    server.child->signal(SIGTERM);
    std::this_thread::sleep_for(300ms);
    auto refused = postJob(*c, scene, tinySettings(1));
    EXPECT_EQ(statusAndCode(refused), "503 shutting_down");
    EXPECT_FALSE(refused->get_header_value("Retry-After").empty());
    auto w = client(server.url, kWorkerToken);
    auto lease = w->Post("/api/v1/leases", R"({"worker":"wkr_0000000000000000"})", "application/json");
    EXPECT_EQ(statusAndCode(lease), "503 shutting_down");
    // Reads are still answered while draining.
    EXPECT_EQ(jobState(*c, job), "queued");
    EXPECT_EQ(c->Get("/healthz")->status, 200);
    const int status = server.child->waitExit(10s);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << server.log();
}

TEST(Hostile, WorkersRacingForOneJobGetExactlyOneLease) {
    auto dir = scratchDir("hostile_race");
    // Every racer connects from 127.0.0.1: the per-peer connection cap is off here.
    auto server = startServer(dir, {"--client-token", kToken, "--threads", "48", "--max-connections-per-peer", "0"});
    auto c = client(server.url, kToken);
    const std::string scene = uploadGlb(*c, "cornell_box.glb");
    const int kWorkers = 24;
    std::vector<std::string> workers;
    for (int i = 0; i < kWorkers; ++i) {
        auto r = client(server.url, kWorkerToken)
                     ->Post("/api/v1/workers", nlohmann::json{{"name", "racer" + std::to_string(i)}}.dump(),
                            "application/json");
        ASSERT_EQ(r->status, 201) << r->body;
        workers.push_back(body(r)["id"]);
    }
    for (int round = 0; round < 5; ++round) {
        const std::string job = submit(*c, scene, tinySettings(1));
        std::atomic<int> granted{0}, empty{0}, other{0};
        std::latch ready(kWorkers + 1);
        std::vector<std::thread> threads;
        for (int i = 0; i < kWorkers; ++i)
            threads.emplace_back([&, i] {
                auto w = client(server.url, kWorkerToken);
                const std::string req = nlohmann::json{{"worker", workers[size_t(i)]}, {"waitSeconds", 0}}.dump();
                ready.arrive_and_wait();  // all at once
                auto r = w->Post("/api/v1/leases", req, "application/json");
                if (r && r->status == 200) ++granted;
                else if (r && r->status == 204) ++empty;
                else {
                    ++other;
                    std::printf("[ race ] lease request: %s\n", statusAndCode(r).c_str());
                }
            });
        ready.arrive_and_wait();
        for (auto& t : threads) t.join();
        EXPECT_EQ(granted, 1) << "round " << round;
        EXPECT_EQ(empty, kWorkers - 1);
        EXPECT_EQ(other, 0);
        EXPECT_EQ(jobState(*c, job), "leased");
    }
}

TEST(Hostile, DeletingARunningJobStopsItsWorkerWithinAPassAndRemovesItsFiles) {
    auto dir = scratchDir("hostile_delete");
    auto server = startServer(dir, {"--client-token", kToken});
    auto c = client(server.url, kToken);
    const std::string scene = uploadGlb(*c, "cornell_box.glb");
    const std::string job = submit(*c, scene, tinySettings(100000));
    auto worker = startWorker(server.url, dir, "w", kWorkerToken, {"--checkpoint-every", "0"});
    ASSERT_TRUE(
        waitFor([&] { return body(c->Get(("/api/v1/jobs/" + job).c_str())).value("checkpointPasses", 0) >= 2; }, 60s))
        << worker->log();
    const std::filesystem::path files = server.dataDir / "jobs" / job;
    ASSERT_TRUE(std::filesystem::exists(files / "checkpoint.bin"));
    ASSERT_EQ(c->Delete(("/api/v1/jobs/" + job).c_str())->status, 204);
    auto stopped = [&] {
        const std::string log = worker->log();  // "job stopped (why) job=<id> ..."
        const size_t at = log.find("job stopped (");
        return at != std::string::npos && log.find("job=" + job, at) != std::string::npos;
    };
    EXPECT_TRUE(waitFor(stopped, 10s)) << worker->log();
    EXPECT_NE(worker->log().find("HTTP 404"), std::string::npos) << worker->log();
    // An upload in flight at the delete lands, sees the job gone and removes its file
    // (handlers/workers.cpp, requireLiveAfterWrite): on a loaded machine its fsync can
    // take longer than any fixed pause, so wait for the folder to go.
    EXPECT_TRUE(waitFor([&] { return !std::filesystem::exists(files); }, 10s)) << "files of the deleted job are left";
    EXPECT_EQ(statusAndCode(c->Get(("/api/v1/jobs/" + job).c_str())), "404 not_found");
    // The worker is free: it takes the next job and finishes it.
    const std::string next = submit(*c, scene, tinySettings(2));
    EXPECT_TRUE(waitFor([&] { return jobState(*c, next) == "done"; }, 60s)) << worker->log();
    worker->terminate();
}

TEST(Hostile, AHugeDeclaredBodyIsRefusedFromItsHeadersAndBadJsonIsA4xx) {
    auto dir = scratchDir("hostile_sizes");
    auto server = startServer(dir, {"--client-token", kToken, "--max-upload-mb", "1"});
    // 100 GB declared, nothing sent: the answer comes at once, not after a read timeout.
    const int fd = connectFrom("127.0.0.1", portOf(server.url));
    ASSERT_GE(fd, 0);
    const std::string head = "POST /api/v1/scenes HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + kToken +
                             "\r\nContent-Type: model/gltf-binary\r\nContent-Length: 100000000000\r\n\r\n";
    send(fd, head.data(), head.size(), MSG_NOSIGNAL);
    timeval tv{5, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    const auto t0 = std::chrono::steady_clock::now();
    std::string answer;
    char buffer[4096];
    ssize_t n;
    while (answer.find("}}") == std::string::npos && (n = recv(fd, buffer, sizeof buffer, 0)) > 0)
        answer.append(buffer, size_t(n));
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
    EXPECT_EQ(answer.rfind("HTTP/1.1 413", 0), 0u) << answer;
    EXPECT_NE(answer.find("too_large"), std::string::npos) << answer;
    close(fd);

    auto c = client(server.url, kToken);
    const std::string scene = uploadGlb(*c, "cornell_box.glb");
    auto post = [&](const std::string& json) {
        return statusAndCode(c->Post("/api/v1/jobs", json, "application/json"));
    };
    const std::string s = R"({"scene":")" + scene + R"(",)";
    EXPECT_EQ(post(std::string(200000, '[') + std::string(200000, ']')), "400 invalid_json");
    EXPECT_EQ(post(""), "400 invalid_json");
    EXPECT_EQ(post("null"), "400 invalid_json");
    EXPECT_EQ(post("\xff\xfe{}"), "400 invalid_json");
    EXPECT_EQ(post(s + R"("settings":[1,2]})"), "400 invalid_settings");
    EXPECT_EQ(post(s + R"("settings":"fast"})"), "400 invalid_settings");
    EXPECT_EQ(post(s + R"("settings":{"passes":1e999}})"), "400 invalid_json");
    EXPECT_EQ(post(s + R"("settings":{"passes":2.5}})"), "400 invalid_settings");
    EXPECT_EQ(post(s + R"("settings":{"passes":-1}})"), "422 out_of_range");
    EXPECT_EQ(post(s + R"("settings":{"passes":99999999999999999999}})"), "422 out_of_range");
    EXPECT_EQ(post(s + R"("settings":{"exposure":Infinity}})"), "400 invalid_json");
    EXPECT_EQ(post(s + R"("priority":1000})"), "422 out_of_range");
    EXPECT_EQ(post(s + R"("name":42})"), "400 wrong_type");
    EXPECT_EQ(post(s + R"("scene":"x","scene":"y"})"), "422 unknown_scene");
    EXPECT_EQ(post(R"({"scene":null})"), "400 missing_field");
    EXPECT_EQ(post(R"({"scene":12})"), "400 wrong_type");
    EXPECT_EQ(statusAndCode(c->Get("/api/v1/jobs?limit=abc")), "400 invalid_parameter");
    EXPECT_EQ(statusAndCode(c->Get("/api/v1/jobs?offset=-1")), "400 invalid_parameter");
    EXPECT_EQ(statusAndCode(c->Get("/api/v1/scenes?limit=1000")), "400 invalid_parameter");
    EXPECT_EQ(c->Get("/healthz")->status, 200);
}

}  // namespace
}  // namespace pf::test
