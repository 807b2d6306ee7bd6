#include "service/worker_loop.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "api/paths.h"
#include "common/error.h"
#include "common/log.h"
#include "common/sha256.h"

namespace pf::service {
namespace {

bool refused(int status) { return status == 401 || status == 403; }

bool leaseGone(int status) { return status == 404 || status == 409 || status == 410; }

std::string readFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

bool isHex64(const std::string& s) {
    if (s.size() != 64) return false;
    for (char c : s)
        if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
    return true;
}

std::string hashOf(const std::string& bytes) {
    return sha256Hex({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
}

}  // namespace

std::string_view toString(WorkerState s) {
    switch (s) {
        case WorkerState::kRegistering: return "registering";
        case WorkerState::kPolling: return "polling";
        case WorkerState::kRunning: return "running";
        case WorkerState::kQuarantined: return "quarantined";
        case WorkerState::kBackingOff: return "backingOff";
        case WorkerState::kStopped: return "stopped";
        case WorkerState::kFailed: return "failed";
    }
    return "failed";
}

Transition next(WorkerState state, const api::Reply& r, LoopDelays& d, int64_t nowMs) {
    if (state == WorkerState::kRegistering) {
        if (r.status == 201) {
            d.registerMs = 250;
            return {WorkerState::kPolling, 0};
        }
        if (refused(r.status)) return {WorkerState::kFailed, 0};
        const int wait = d.registerMs;
        d.registerMs = std::min(d.registerMs * 2, 10'000);
        return {WorkerState::kRegistering, wait};
    }
    // kPolling: the reply to a lease request.
    if (r.status == 204 || r.status == 200) {
        d.backoffMs = 250;
        d.quarantineMs = 1000;
        return {r.status == 200 ? WorkerState::kRunning : WorkerState::kPolling, 0};
    }
    if (r.status == 422) return {WorkerState::kRegistering, 0};  // the server forgot us (a new data directory)
    if (r.status == 403 && r.errorCode() == api::ErrorCode::kWorkerQuarantined) {
        // Out of rotation after too many failed leases in a row: ask again with a
        // growing delay (1 s doubling to 30 s, never past the cool-down's end) so that
        // a client's enable is noticed soon without polling the server hot.
        const nlohmann::json details = r.errorDetails();
        const int64_t until = details.contains("until") && details["until"].is_number_integer()
                                  ? details["until"].get<int64_t>()
                                  : 0;
        const int64_t left = std::max<int64_t>(until - nowMs, 0);
        const int64_t wait = std::min<int64_t>(d.quarantineMs, std::max<int64_t>(left, 1000));
        d.quarantineMs = std::min(d.quarantineMs * 2, 30'000);
        return {WorkerState::kQuarantined, wait};
    }
    if (refused(r.status)) return {WorkerState::kFailed, 0};
    const int wait = d.backoffMs;
    d.backoffMs = std::min(d.backoffMs * 2, 10'000);
    return {WorkerState::kBackingOff, wait};
}

void waitUnlessStopped(const Clock& clock, const std::atomic<bool>& stop, int64_t ms) {
    for (int64_t waited = 0; waited < ms && !stop; waited += 50) clock.sleepMs(50);
}

void backoff(const Clock& clock, const std::atomic<bool>& stop, int& delayMs, int capMs) {
    waitUnlessStopped(clock, stop, delayMs);
    delayMs = std::min(delayMs * 2, capMs);
}

double callSecondsFor(double leaseSeconds) { return std::clamp(leaseSeconds / 3.0, 0.5, 10.0); }

LeaseKeeper::LeaseKeeper(api::WorkerApi& api, const Clock& clock, const std::atomic<bool>& stop, std::string leaseId,
                         std::string jobId, double leaseSeconds)
    : m_api(api),
      m_clock(clock),
      m_stop(stop),
      m_leaseId(std::move(leaseId)),
      m_jobId(std::move(jobId)),
      m_leaseSeconds(leaseSeconds),
      m_confirmedMs(clock.nowMs()) {}

void LeaseKeeper::throwIfEnded(const api::Reply& r) const {
    if (r.status == 200 && api::HeartbeatReply::fromJson(r.json()).cancel) throw LeaseEnded("cancelled", r.status);
    if (leaseGone(r.status)) throw LeaseEnded("heartbeat: HTTP " + std::to_string(r.status), r.status);
}

api::Reply LeaseKeeper::keep(const api::Heartbeat& pass) {
    api::Reply hb = m_api.heartbeat(m_leaseId, pass);
    throwIfEnded(hb);
    if (hb.status == 200) {
        m_confirmedMs = m_clock.nowMs();
        return hb;
    }
    const double silent = secondsSinceConfirmed();
    if (silent <= m_leaseSeconds) {
        log::warn("worker", "heartbeat failed, continuing",
                  {{"job", m_jobId}, {"lease", m_leaseId}, {"status", hb.status}});
        return hb;
    }
    log::warn("worker", "no heartbeat answered for longer than the lease: pausing the job until the server answers",
              {{"job", m_jobId}, {"lease", m_leaseId}, {"silentSeconds", silent}, {"leaseSeconds", m_leaseSeconds}});
    const double giveUp = std::max(30.0, 10.0 * m_leaseSeconds);
    const api::Heartbeat progressOnly{pass.passes, pass.errorEstimate, std::nullopt, std::nullopt};
    int delay = 250;
    while (!m_stop) {
        hb = m_api.heartbeat(m_leaseId, progressOnly);
        throwIfEnded(hb);
        if (hb.status == 200) {
            log::info("worker", "the server answered and still holds the lease: resuming",
                      {{"job", m_jobId}, {"lease", m_leaseId}});
            m_confirmedMs = m_clock.nowMs();
            return hb;
        }
        if (secondsSinceConfirmed() > giveUp)
            throw LeaseEnded("no answer from the server for " + std::to_string(int(giveUp)) +
                             " s: lease presumed lost");
        backoff(m_clock, m_stop, delay);
        delay = std::min(delay, 1000);  // notice the server's return within a second
    }
    throw LeaseEnded("worker stopping");
}

std::string sceneBytes(api::WorkerApi& api, const Clock& clock, const std::atomic<bool>& stop,
                       const std::filesystem::path& cacheDir, const api::Lease::Scene& scene) {
    if (!isHex64(scene.id) || (scene.format != "glb" && scene.format != "gltf"))
        throw SceneError("worker: the lease names a bad scene");
    const std::filesystem::path cached = cacheDir / "scenes" / (scene.id + "." + scene.format);
    if (std::filesystem::exists(cached)) {
        std::string bytes = readFile(cached);
        if (hashOf(bytes) == scene.id) return bytes;
    }
    int delay = 250;
    for (int attempt = 0; attempt < 8; ++attempt) {
        const api::Reply r = api.get(api::paths::sceneFile(scene.id));
        if (r.status == 200) {
            if (hashOf(r.body) != scene.id) throw SceneError("worker: the downloaded scene does not match its hash");
            const std::filesystem::path tmp = cached.string() + ".tmp";
            std::ofstream(tmp, std::ios::binary).write(r.body.data(), std::streamsize(r.body.size()));
            std::filesystem::rename(tmp, cached);
            return r.body;
        }
        if (r.status >= 400 && r.status < 500) throw LeaseEnded("scene download: HTTP " + std::to_string(r.status));
        backoff(clock, stop, delay);
    }
    throw LeaseEnded("scene download: the server is away");
}

WorkerLoop::WorkerLoop(api::WorkerApi& api, const Clock& wallClock, const Clock& steadyClock,
                       const std::atomic<bool>& stop, LoopOptions options)
    : m_api(api), m_wall(wallClock), m_steady(steadyClock), m_stop(stop), m_options(std::move(options)) {}

int WorkerLoop::run(const api::WorkerRegistration& registration, LeaseRunner& runner) {
    LoopDelays delays;
    bool registered = false;
    m_state = WorkerState::kRegistering;
    while (true) {
        if (m_stop) {
            // Stopped while registering again (the server forgot us): as before, 1.
            const bool reRegistering = m_state == WorkerState::kRegistering && registered;
            m_state = WorkerState::kStopped;
            return reRegistering ? 1 : 0;
        }
        if (m_state == WorkerState::kPolling && m_options.maxJobs > 0 && m_jobs >= m_options.maxJobs) {
            m_state = WorkerState::kStopped;
            return 0;
        }
        const WorkerState state = m_state;
        const api::Reply r = state == WorkerState::kRegistering
                                 ? m_api.registerWorker(registration)
                                 : m_api.requestLease({m_workerId, m_options.pollSeconds});
        const Transition t = next(state, r, delays, m_wall.nowMs());
        switch (t.next) {
            case WorkerState::kFailed:
                log::error("worker", "the server refused the worker token",
                           state == WorkerState::kPolling ? log::Fields{{"worker", m_workerId}, {"status", r.status}}
                                                          : log::Fields{{"status", r.status}});
                m_state = WorkerState::kFailed;
                return 1;
            case WorkerState::kRegistering:
                if (state == WorkerState::kRegistering) {
                    log::warn("worker", "cannot register, retrying", {{"status", r.status}});
                    waitUnlessStopped(m_steady, m_stop, t.waitMs);
                }
                m_state = WorkerState::kRegistering;
                break;
            case WorkerState::kPolling:
                if (state == WorkerState::kRegistering) {
                    m_workerId = r.json().value("id", "");
                    registered = true;
                    log::info("worker", "registered with " + m_options.serverUrl, {{"worker", m_workerId}});
                }
                m_state = WorkerState::kPolling;
                break;
            case WorkerState::kRunning:
                m_state = WorkerState::kRunning;
                runLease(r, runner);
                ++m_jobs;
                m_state = WorkerState::kPolling;
                break;
            case WorkerState::kQuarantined: {
                m_state = WorkerState::kQuarantined;
                const int64_t until = r.errorDetails().value("until", int64_t(0));
                const int64_t left = std::max<int64_t>(until - m_wall.nowMs(), 0);
                log::warn("worker: quarantined by the server after repeated failed leases, for " +
                          std::to_string(left / 1000) + " s more (until a client enables it: POST " +
                          api::paths::workerEnable(m_workerId) + "); waiting " + std::to_string(t.waitMs / 1000) +
                          " s");
                waitUnlessStopped(m_steady, m_stop, t.waitMs);
                m_state = WorkerState::kPolling;
                break;
            }
            case WorkerState::kBackingOff:
                m_state = WorkerState::kBackingOff;
                log::warn("worker", "lease request failed, backing off",
                          {{"worker", m_workerId}, {"status", r.status}});
                waitUnlessStopped(m_steady, m_stop, t.waitMs);
                m_state = WorkerState::kPolling;
                break;
            case WorkerState::kStopped: m_state = WorkerState::kStopped; return 0;
        }
    }
}

void WorkerLoop::runLease(const api::Reply& reply, LeaseRunner& runner) {
    api::Lease lease;
    try {
        lease = api::Lease::fromJson(reply.json());
    } catch (const api::WireError& e) {
        log::error("worker", std::string("the server sent a lease that does not follow the API: ") + e.what());
        const nlohmann::json j = reply.json();
        if (j.is_object() && j.contains("id") && j["id"].is_string())
            m_api.fail(j["id"].get<std::string>(), std::string(e.what()).substr(0, 1900));
        return;
    }
    LeaseKeeper keeper(m_api, m_steady, m_stop, lease.id, lease.job.id, lease.ttlSeconds);
    const int startPass = lease.checkpoint ? lease.checkpoint->passes : 0;
    log::info("worker", "leased a job", {{"job", lease.job.id}, {"lease", lease.id}, {"worker", m_workerId},
                                         {"startPass", startPass}, {"leaseSeconds", lease.ttlSeconds}});
    // While the lease lives, no call may block for long; the defaults come back after it.
    const double defaultCallSeconds = m_api.callSeconds();
    m_api.setCallSeconds(std::min(defaultCallSeconds, callSecondsFor(lease.ttlSeconds)));
    struct RestoreTimeout {
        api::WorkerApi& api;
        double seconds;
        ~RestoreTimeout() { api.setCallSeconds(seconds); }
    } restoreTimeout{m_api, defaultCallSeconds};
    try {
        runner.run(lease, keeper);
    } catch (const LeaseEnded& e) {
        log::info("worker", std::string("job stopped (") + e.what() + ")",
                  {{"job", lease.job.id}, {"lease", lease.id}, {"status", e.status()}});
    } catch (const std::exception& e) {
        // A bad scene, settings or a GL failure: the server retries it elsewhere up to its limit.
        log::error("worker", std::string("job failed: ") + e.what(), {{"job", lease.job.id}, {"lease", lease.id}});
        m_api.fail(lease.id, std::string(e.what()).substr(0, 1900));
    }
}

}  // namespace pf::service
