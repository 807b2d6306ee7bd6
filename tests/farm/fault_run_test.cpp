// Faults at scale (issue 16): a farm of real processes — photonfarm-server on a data
// directory and W `photonfarm worker`s on llvmpipe, 2 s leases, a checkpoint after
// every pass — is kept busy with small jobs while faults are injected at random:
//   worker-kill   SIGKILL of a worker (started again at once)
//   server-kill   SIGKILL of the server (started again on the same directory and port)
//   worker-stop   SIGSTOP of a worker for longer than the lease, then SIGCONT
//   busy-store    a second SQLite connection holds the write lock for 1.5 s
//   full-disk     the data directory (a tmpfs, with root only) full for 1 s
// (Cut links need network namespaces: Farm.LostHosts does those.) Each fault's
// recovery is timed: from the fault until the job it hit (a worker's) or the farm (the
// rest) makes progress again. At the end, from the server's own SQLite file: every job
// done, with exactly one accepted (done) lease and one done event; no job re-leased
// before its expired lease ran out; every result equal to a CLI render of the same
// settings. The numbers are printed and written to build/farm-artifacts/fault-run.json.
//
// FAULT_RUN_FAULTS (12), FAULT_RUN_WORKERS (2), FAULT_RUN_SEED (1) size it: the suite
// runs the quick default; the fault-run script beside this file runs the long one (1000 faults).
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "store/database.h"
#include "support/child_process.h"
#include "support/http_client.h"
#include "support/image_compare.h"
#include "support/small_disk.h"
#include "support/sqlite_lock_holder.h"
#include "support/test_paths.h"

namespace pf::test {
namespace {

using namespace std::chrono;
using Clock = steady_clock;
const std::string kBin = PHOTONFARM_BINARY_DIR;
const std::string kClient = "fault-run-client", kWorker = "fault-run-worker";
constexpr int kPasses = 240, kLeaseSeconds = 2;  // a job lasts a few seconds: faults meet running jobs
constexpr int kSeeds = 3;  // jobs cycle through seeds 1..3: three CLI renders to compare with

int envInt(const char* name, int fallback) {
    const char* v = std::getenv(name);
    return v && *v ? std::atoi(v) : fallback;
}

double since(Clock::time_point t) { return duration<double>(Clock::now() - t).count(); }

nlohmann::json jobSettings(int seed) {
    // No photons: a resumed job draws the same numbers, so its image is the CLI's exactly.
    return {{"width", 16}, {"height", 12}, {"passes", kPasses}, {"photons", 0}, {"seed", seed}};
}

class Farm {
public:
    Farm(const std::filesystem::path& dir, int workers) : m_dir(dir), m_disk(dir / "disk", 2048), m_workers(workers) {
        m_data = (m_disk.mounted ? m_disk.dir : dir) / "data";
        startServer("0");
        m_port = std::to_string(std::stoi(readText(m_dir / "port")));
        m_url = "http://127.0.0.1:" + m_port;
        for (int i = 0; i < workers; ++i) startWorker(i);
    }

    void startServer(const std::string& port) {
        std::filesystem::remove(m_dir / "port");
        m_server = std::make_unique<Child>(
            std::vector<std::string>{kBin + "/server/photonfarm-server", "--data", m_data.string(), "--port", port,
                                     "--port-file", (m_dir / "port").string(), "--client-token", kClient,
                                     "--worker-token", kWorker, "--lease-seconds", std::to_string(kLeaseSeconds),
                                     "--sweep-interval-ms", "100", "--preview-interval-ms", "100"},
            m_dir / ("server-" + std::to_string(++m_serverStarts) + ".log"));
        EXPECT_TRUE(waitFor([&] { return std::filesystem::exists(m_dir / "port"); }, 20s)) << m_server->log();
    }
    void killServer() {
        m_server->kill9();
        std::this_thread::sleep_for(200ms);
        startServer(m_port);
    }
    void startWorker(int i) {
        const std::string name = "w" + std::to_string(i);
        m_worker[i] = std::make_unique<Child>(
            std::vector<std::string>{kBin + "/worker/photonfarm", "worker", "--server", m_url, "--token", kWorker,
                                     "--name", name, "--cache-dir", (m_dir / ("cache-" + name)).string(),
                                     "--poll-seconds", "1", "--preview-every", "0.5", "--checkpoint-every", "0"},
            m_dir / (name + "-" + std::to_string(++m_workerStarts) + ".log"),
            std::vector<std::string>{"LP_NUM_THREADS=1"});
    }
    Child& worker(int i) { return *m_worker.at(i); }
    void stopAll() {
        for (auto& [i, w] : m_worker) w->terminate();
        if (m_server) m_server->terminate();
    }

    std::unique_ptr<httplib::Client> client() const { return test::client(m_url, kClient, 10); }
    const std::filesystem::path& data() const { return m_data; }
    SmallDisk& disk() { return m_disk; }
    int workers() const { return m_workers; }

private:
    std::filesystem::path m_dir, m_data;
    SmallDisk m_disk;
    int m_workers;
    std::string m_port, m_url;
    std::unique_ptr<Child> m_server;
    std::map<int, std::unique_ptr<Child>> m_worker;
    int m_serverStarts = 0, m_workerStarts = 0;
};

// What the server says about progress: passes of the live jobs, done jobs by count.
struct Progress {
    std::map<std::string, int> passes;  // live job → passes
    std::map<std::string, std::string> workerOf;  // live job → worker id
    int done = 0;
    bool ok = false;
    int64_t total() const {
        int64_t n = int64_t(done) * kPasses;
        for (const auto& [id, p] : passes) n += p;
        return n;
    }
};

Progress progress(httplib::Client& c) {
    Progress p;
    for (const char* state : {"leased", "running"}) {
        auto r = c.Get(std::string("/api/v1/jobs?limit=100&state=") + state);
        if (!r || r->status != 200) return p;
        const nlohmann::json list = body(r);  // kept: a range-for over a temporary's member dangles
        for (const auto& j : list["jobs"]) {
            p.passes[j["id"]] = j["passes"];
            if (j["worker"].is_string()) p.workerOf[j["id"]] = j["worker"];
        }
    }
    auto m = c.Get("/metrics");
    if (!m || m->status != 200) return p;
    const std::string key = "photonfarm_jobs{state=\"done\"} ";
    const size_t at = m->body.find(key);
    if (at == std::string::npos) return p;
    p.done = std::stoi(m->body.substr(at + key.size()));
    p.ok = true;
    return p;
}

// The ids the server gave workers of this name (each start registers again).
std::set<std::string> workerIds(httplib::Client& c, const std::string& name) {
    std::set<std::string> out;
    auto r = c.Get("/api/v1/workers");
    const nlohmann::json list = body(r);
    if (r && r->status == 200)
        for (const auto& w : list["workers"])
            if (w["name"] == name) out.insert(w["id"].get<std::string>());
    return out;
}

struct Fault {
    std::string kind;
    double recoverySeconds = -1;  // -1: did not recover within the deadline
    bool hitAJob = false;
};

// Seconds from `from` until each of the jobs progressed past where it was (passes
// beyond, or done) or, with none given, the farm's total progress grew; -1 when that
// did not happen within a minute.
double recover(httplib::Client& c, const Progress& before, const std::set<std::string>& jobs, Clock::time_point from,
               const std::function<void()>& keepBusy) {
    const bool ok = waitFor(
        [&] {
            keepBusy();  // a queue left empty by a refused submission would never progress
            if (jobs.empty()) {
                const Progress now = progress(c);
                return now.ok && (now.total() > before.total() || (now.passes.empty() && now.done > before.done));
            }
            for (const auto& job : jobs) {
                const nlohmann::json j = getJob(c, job);
                if (!j.is_object()) return false;
                if (j["state"] != "done" && j["passes"].get<int>() <= before.passes.at(job)) return false;
            }
            return true;
        },
        60s);
    return ok ? since(from) : -1;
}

// Keeps 2 jobs per worker live; keys make a submission that the server lost the answer
// to (a kill, a full disk) the same job when sent again.
void topUp(httplib::Client& c, const std::string& scene, int& submitted, int workers) {
    auto m = c.Get("/metrics");
    if (!m || m->status != 200) return;
    int live = 0;
    for (const char* s : {"queued", "leased", "running"}) {
        const std::string key = std::string("photonfarm_jobs{state=\"") + s + "\"} ";
        const size_t at = m->body.find(key);
        if (at != std::string::npos) live += std::stoi(m->body.substr(at + key.size()));
    }
    while (live < 2 * workers) {
        auto r = postJob(c, scene, jobSettings(1 + submitted % kSeeds),
                         {{"Idempotency-Key", "job-" + std::to_string(submitted)}});
        if (!r || (r->status != 201 && r->status != 200)) return;  // the next round sends the same key
        ++submitted;
        ++live;
    }
}

std::string percentiles(std::vector<double> v) {
    if (v.empty()) return "-";
    std::sort(v.begin(), v.end());
    auto at = [&](double q) { return v[std::min(v.size() - 1, size_t(q * double(v.size())))]; };
    char buf[96];
    std::snprintf(buf, sizeof buf, "p50 %.2f s  p95 %.2f s  max %.2f s", at(0.5), at(0.95), v.back());
    return buf;
}

TEST(FaultRun, EveryJobIsDoneOnceAndEqualsTheCliRender) {
    const int faults = envInt("FAULT_RUN_FAULTS", 12), workers = envInt("FAULT_RUN_WORKERS", 2);
    const unsigned seed = unsigned(envInt("FAULT_RUN_SEED", 1));
    const auto dir = scratchDir("fault_run");
    Farm farm(dir, workers);
    // One client throughout: it connects again after the server was killed.
    const std::unique_ptr<httplib::Client> c = farm.client();
    const std::string scene = uploadGlb(*c, "cornell_box.glb");
    ASSERT_FALSE(scene.empty());
    std::vector<std::string> kinds = {"worker-kill", "server-kill", "worker-stop", "busy-store"};
    if (farm.disk().mounted) kinds.push_back("full-disk");
    std::printf("fault run: %d faults over %d workers, seed %u, kinds:", faults, workers, seed);
    for (const auto& k : kinds) std::printf(" %s", k.c_str());
    std::printf("%s\n",
                farm.disk().mounted ? "" : ("; full-disk left out: mounting a tmpfs " + farm.disk().why).c_str());

    std::mt19937 rng(seed);
    int submitted = 0;
    std::vector<Fault> done;
    const auto start = Clock::now();
    for (int k = 0; k < faults; ++k) {
        topUp(*c, scene, submitted, workers);
        std::this_thread::sleep_for(milliseconds(300 + int(rng() % 700)));
        Fault f{kinds[rng() % kinds.size()]};
        const int w = int(rng() % unsigned(workers));
        Progress before = progress(*c);
        std::set<std::string> hit;  // the jobs the fault's worker held
        if (f.kind == "worker-kill" || f.kind == "worker-stop") {
            const auto ids = workerIds(*c, "w" + std::to_string(w));
            for (const auto& [job, worker] : before.workerOf)
                if (ids.count(worker)) hit.insert(job);
        }
        auto at = Clock::now();
        std::thread resume;
        if (f.kind == "worker-kill") {
            farm.worker(w).kill9();
            farm.startWorker(w);
        } else if (f.kind == "server-kill") {
            farm.killServer();
        } else if (f.kind == "worker-stop") {
            // Stopped past its lease; the recovery of its job is timed meanwhile.
            farm.worker(w).signal(SIGSTOP);
            resume = std::thread([&farm, w] {
                std::this_thread::sleep_for(milliseconds(kLeaseSeconds * 1000 + 500));
                farm.worker(w).signal(SIGCONT);
            });
        } else if (f.kind == "busy-store") {
            {
                SqliteLockHolder lock(farm.data() / "photonfarm.db");
                std::this_thread::sleep_for(1500ms);
            }
            at = Clock::now();  // a fault that lasts: recovery counts from its end
            before = progress(*c);
        } else if (f.kind == "full-disk") {
            EXPECT_TRUE(farm.disk().fill());
            std::this_thread::sleep_for(1000ms);
            farm.disk().makeRoom();
            at = Clock::now();
            before = progress(*c);
        }
        if (f.kind == "worker-kill" || f.kind == "worker-stop") {
            // Where its jobs stand now that it cannot move them (a call in flight lands first).
            std::this_thread::sleep_for(100ms);
            before = progress(*c);
            for (auto it = hit.begin(); it != hit.end();)
                it = before.passes.count(*it) ? std::next(it) : hit.erase(it);  // finished meanwhile
        }
        f.hitAJob = !hit.empty();
        // Jobs are always queued (topUp), so the farm progresses again once it recovered.
        f.recoverySeconds = recover(*c, before, hit, at, [&] { topUp(*c, scene, submitted, workers); });
        if (resume.joinable()) resume.join();
        EXPECT_GE(f.recoverySeconds, 0) << f.kind << " #" << k << ": no progress within 60 s";
        done.push_back(f);
    }

    // The rest of the work, without faults.
    topUp(*c, scene, submitted, 0);
    const bool finished = waitFor(
        [&] {
            const Progress p = progress(*c);
            return p.ok && p.done >= submitted;
        },
        seconds(120 + 5 * submitted));
    const double seconds = since(start);
    farm.stopAll();
    EXPECT_TRUE(finished) << "not every job finished";

    // The server's own records.
    server::Database db(farm.data() / "photonfarm.db");
    auto rows = [&](const std::string& sql) {
        server::Statement s = db.prepare(sql);
        std::vector<std::vector<std::string>> out;
        while (s.step()) out.push_back({s.text(0), s.text(1), s.text(2)});
        return out;
    };
    const auto jobs = rows("SELECT id, state, json_extract(settings, '$.seed') FROM jobs");
    int notDone = 0, twice = 0, differing = 0, overlapping = 0;
    std::map<std::string, int> accepted, doneEvents;
    for (const auto& r : rows("SELECT job_id, COUNT(*), '' FROM leases WHERE state = 'done' GROUP BY job_id"))
        accepted[r[0]] = std::stoi(r[1]);
    for (const auto& r : rows("SELECT job_id, COUNT(*), '' FROM events WHERE type = 'state' AND "
                              "json_extract(data, '$.state') = 'done' GROUP BY job_id"))
        doneEvents[r[0]] = std::stoi(r[1]);
    overlapping = int(rows("SELECT a.id, b.id, '' FROM leases a JOIN leases b ON a.job_id = b.job_id AND a.id != b.id "
                           "WHERE a.state = 'expired' AND b.created_ms > a.created_ms AND b.created_ms < a.expires_ms")
                          .size());
    std::map<int, Image> cli;
    for (int s = 1; s <= kSeeds; ++s) {
        std::ofstream(dir / "settings.json") << jobSettings(s).dump();
        const std::string cmd = kBin + "/worker/photonfarm render " + scenePath("cornell_box.glb").string() + " -o " +
                                (dir / "cli.exr").string() + " --settings " + (dir / "settings.json").string() +
                                " --quiet > " + (dir / "cli.log").string() + " 2>&1";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << readText(dir / "cli.log");
        cli[s] = readImage(dir / "cli.exr");
    }
    for (const auto& j : jobs) {
        if (j[1] != "done") ++notDone;
        if (accepted[j[0]] > 1 || doneEvents[j[0]] > 1) ++twice;
        if (accepted[j[0]] != 1 || doneEvents[j[0]] != 1) continue;
        const auto file = farm.data() / "jobs" / j[0] / "result.exr";
        if (!std::filesystem::exists(file) || relativeDifference(readImage(file), cli[std::stoi(j[2])]) >= 1e-4)
            ++differing;
    }
    const int lost = submitted - int(jobs.size()) + notDone;

    // The numbers.
    std::map<std::string, std::vector<double>> byKind;
    int hitJobs = 0;
    for (const auto& f : done) {
        byKind[f.kind].push_back(f.recoverySeconds);
        hitJobs += f.hitAJob;
    }
    nlohmann::json summary = {{"faults", done.size()}, {"workers", workers}, {"seed", seed}, {"jobs", submitted},
                              {"seconds", seconds}, {"lost", lost}, {"renderedTwice", twice},
                              {"differFromCli", differing}, {"reLeasedBeforeExpiry", overlapping},
                              {"faultsThatHitARunningJob", hitJobs}, {"recoverySeconds", nlohmann::json::object()}};
    std::printf("fault run: %zu faults, %d jobs, %.0f s; lost %d, rendered twice %d, differing from the CLI %d, "
                "re-leased before expiry %d; %d worker faults hit a running job (recovery: that job's progress; "
                "the rest: the farm's)\n",
                done.size(), submitted, seconds, lost, twice, differing, overlapping, hitJobs);
    for (const auto& [kind, v] : byKind) {
        std::printf("  %-12s %4zu  recovery %s\n", kind.c_str(), v.size(), percentiles(v).c_str());
        summary["recoverySeconds"][kind] = v;
    }
    std::filesystem::create_directories(std::filesystem::path(PHOTONFARM_BINARY_DIR) / "farm-artifacts");
    std::ofstream(std::filesystem::path(PHOTONFARM_BINARY_DIR) / "farm-artifacts" / "fault-run.json")
        << summary.dump(1);
    EXPECT_EQ(lost, 0);
    EXPECT_EQ(twice, 0);
    EXPECT_EQ(differing, 0);
    EXPECT_EQ(overlapping, 0);
    EXPECT_EQ(int(done.size()), faults);
}

}  // namespace
}  // namespace pf::test
