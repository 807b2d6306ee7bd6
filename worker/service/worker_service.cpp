#include "service/worker_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/log.h"
#include "core/sha256.h"
#include "gl/egl_context.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "render/settings_pose.h"
#include "render_settings.h"
#include "scene/gltf_loader.h"
#include "service/checkpoint_codec.h"
#include "service/server_client.h"
#include "service/tile_sender.h"

namespace pf::service {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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

// The error code of an error answer ({"error": {"code": ...}}), or "".
std::string errorCode(const Reply& r) {
    const nlohmann::json body = r.json();
    if (!body.is_object() || !body.contains("error") || !body["error"].is_object()) return "";
    auto code = body["error"].find("code");
    return code != body["error"].end() && code->is_string() ? code->get<std::string>() : "";
}

// The lease ended on the server's side: cancelled, expired, moved on, deleted (status:
// the HTTP status that said so, 0 when none did).
struct LeaseEnded {
    std::string why;
    int status = 0;
};

// A heartbeat call answered at once must not outlast the lease it keeps alive.
double callSecondsFor(double leaseSeconds) { return std::clamp(leaseSeconds / 3.0, 0.5, 10.0); }

}  // namespace

WorkerService::WorkerService(WorkerOptions options) : m_options(std::move(options)) {
    if (m_options.cacheDir.empty()) m_options.cacheDir = std::filesystem::temp_directory_path() / "photonfarm-worker";
    std::filesystem::create_directories(m_options.cacheDir / "scenes");
    std::filesystem::create_directories(m_options.cacheDir / "tmp");
}

void WorkerService::backoff(int& delayMs) {
    for (int waited = 0; waited < delayMs && !m_stop; waited += 50)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    delayMs = std::min(delayMs * 2, 10'000);
}

bool WorkerService::registerWithServer(ServerClient& client, const nlohmann::json& registration) {
    int delay = 250;
    while (!m_stop) {
        const Reply r = client.registerWorker(registration);
        if (r.status == 201) {
            m_workerId = r.json().value("id", "");
            log::info("worker", "registered with " + m_options.serverUrl, {{"worker", m_workerId}});
            return true;
        }
        if (r.status == 401 || r.status == 403) {
            log::error("worker", "the server refused the worker token", {{"status", r.status}});
            return false;
        }
        log::warn("worker", "cannot register, retrying", {{"status", r.status}});
        backoff(delay);
    }
    return false;
}

// Out of rotation after too many failed leases in a row: say so once per wait, and ask
// again with a growing delay (1 s doubling to 30 s, never past the cool-down's end) so
// that a client's enable is noticed soon without polling the server hot.
void WorkerService::waitOutQuarantine(const Reply& r, int& delayMs) {
    const nlohmann::json body = r.json();
    const nlohmann::json details = body.is_object() && body.contains("error") && body["error"].is_object()
                                       ? body["error"].value("details", nlohmann::json::object())
                                       : nlohmann::json::object();
    const int64_t until = details.is_object() && details.contains("until") && details["until"].is_number_integer()
                              ? details["until"].get<int64_t>()
                              : 0;
    const int64_t nowMs = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::system_clock::now().time_since_epoch()).count();
    const int64_t left = std::max<int64_t>(until - nowMs, 0);
    log::warn("worker: quarantined by the server after repeated failed leases, for " + std::to_string(left / 1000) +
              " s more (until a client enables it: POST /api/v1/workers/" + m_workerId + "/enable); waiting " +
              std::to_string(std::min<int64_t>(delayMs, std::max<int64_t>(left, 1000)) / 1000) + " s");
    int wait = int(std::min<int64_t>(delayMs, std::max<int64_t>(left, 1000)));
    for (int waited = 0; waited < wait && !m_stop; waited += 50) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    delayMs = std::min(delayMs * 2, 30'000);
}

int WorkerService::run() {
    auto contextOptions = gl::EglContext::optionsFromEnvironment();
    if (m_options.eglDevice >= 0) contextOptions.device = m_options.eglDevice;
    contextOptions.requireHardware = m_options.requireGpu;
    auto context = gl::EglContext::create(contextOptions);  // ContextError on a software renderer with --require-gpu
    const gl::DeviceInfo& device = context->info();
    log::info("worker", "rendering on " + device.describe());

    ServerClient client(m_options.serverUrl, m_options.token, m_options.caCertFile);
    const nlohmann::json registration = {{"name", m_options.name},
                                         {"eglDevice", device.platform + ":" + std::to_string(device.index)},
                                         {"glRenderer", device.renderer},
                                         {"software", device.software}};
    if (!registerWithServer(client, registration)) return m_stop ? 0 : 1;

    int jobs = 0, delay = 250, quarantineDelay = 1000;
    while (!m_stop && (m_options.maxJobs == 0 || jobs < m_options.maxJobs)) {
        const Reply r = client.requestLease(m_workerId, m_options.pollSeconds);
        if (r.status == 204) {
            delay = 250;
            quarantineDelay = 1000;
            continue;
        }
        if (r.status == 200) {
            delay = 250;
            quarantineDelay = 1000;
            runLease(client, r.json());
            ++jobs;
            continue;
        }
        if (r.status == 422) {  // the server forgot us (a new data directory): register again
            if (!registerWithServer(client, registration)) return 1;
            continue;
        }
        if (r.status == 403 && errorCode(r) == "worker_quarantined") {
            waitOutQuarantine(r, quarantineDelay);
            continue;
        }
        if (r.status == 401 || r.status == 403) {
            log::error("worker", "the server refused the worker token", {{"worker", m_workerId}, {"status", r.status}});
            return 1;
        }
        log::warn("worker", "lease request failed, backing off", {{"worker", m_workerId}, {"status", r.status}});
        backoff(delay);
    }
    return 0;
}

std::string WorkerService::sceneBytes(ServerClient& client, const nlohmann::json& scene) {
    const std::string id = scene.value("id", ""), format = scene.value("format", "");
    if (!isHex64(id) || (format != "glb" && format != "gltf")) throw SceneError("worker: the lease names a bad scene");
    const std::filesystem::path cached = m_options.cacheDir / "scenes" / (id + "." + format);
    if (std::filesystem::exists(cached)) {
        std::string bytes = readFile(cached);
        if (sha256Hex({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}) == id) return bytes;
    }
    int delay = 250;
    for (int attempt = 0; attempt < 8; ++attempt) {
        const Reply r = client.get("/api/v1/scenes/" + id + "/file");
        if (r.status == 200) {
            if (sha256Hex({reinterpret_cast<const uint8_t*>(r.body.data()), r.body.size()}) != id)
                throw SceneError("worker: the downloaded scene does not match its hash");
            const std::filesystem::path tmp = cached.string() + ".tmp";
            std::ofstream(tmp, std::ios::binary).write(r.body.data(), std::streamsize(r.body.size()));
            std::filesystem::rename(tmp, cached);
            return r.body;
        }
        if (r.status >= 400 && r.status < 500) throw LeaseEnded{"scene download: HTTP " + std::to_string(r.status)};
        backoff(delay);
    }
    throw LeaseEnded{"scene download: the server is away"};
}

void WorkerService::sendTiles(TileSender& tiles, ServerClient& client, const std::string& leaseId,
                              Renderer& renderer, bool final) {
    const int status = tiles.afterPass(renderer, client, leaseId, renderer.passes(), final);
    if (status == 404 || status == 409 || status == 410) throw LeaseEnded{"tiles: HTTP " + std::to_string(status), status};
}

// Heartbeats: progress (and the pass's time and photon rate, for the server's
// metrics) out, cancellation in. A failed heartbeat is not the end: rendering goes on
// while the server is briefly away. But once nothing has been confirmed for longer
// than the lease, the server has surely expired it and given the job to another
// worker, so rendering more is waste: the job pauses and the worker keeps asking until
// the server answers — 404/409/410 end the lease (LeaseEnded), 200 means the lease
// lived after all and rendering goes on — or gives the lease up after
// max(30 s, 10 leases) without an answer.
Reply WorkerService::keepLease(ServerClient& client, LeaseKeeper& keeper, const PassReport& pass) {
    auto ended = [&](const Reply& r) {
        if (r.status == 200 && r.json().value("cancel", false)) throw LeaseEnded{"cancelled", r.status};
        if (r.status == 404 || r.status == 409 || r.status == 410)
            throw LeaseEnded{"heartbeat: HTTP " + std::to_string(r.status), r.status};
    };
    Reply hb = client.heartbeat(keeper.leaseId, pass.passes, pass.errorEstimate, pass.seconds, pass.photonsPerSecond);
    ended(hb);
    if (hb.status == 200) {
        keeper.confirmed = Clock::now();
        return hb;
    }
    const double silent = secondsSince(keeper.confirmed);
    if (silent <= keeper.leaseSeconds) {
        log::warn("worker", "heartbeat failed, continuing",
                  {{"job", keeper.jobId}, {"lease", keeper.leaseId}, {"status", hb.status}});
        return hb;
    }
    log::warn("worker", "no heartbeat answered for longer than the lease: pausing the job until the server answers",
              {{"job", keeper.jobId}, {"lease", keeper.leaseId}, {"silentSeconds", silent},
               {"leaseSeconds", keeper.leaseSeconds}});
    const double giveUp = std::max(30.0, 10.0 * keeper.leaseSeconds);
    int delay = 250;
    while (!m_stop) {
        hb = client.heartbeat(keeper.leaseId, pass.passes, pass.errorEstimate);
        ended(hb);
        if (hb.status == 200) {
            log::info("worker", "the server answered and still holds the lease: resuming",
                      {{"job", keeper.jobId}, {"lease", keeper.leaseId}});
            keeper.confirmed = Clock::now();
            return hb;
        }
        if (secondsSince(keeper.confirmed) > giveUp)
            throw LeaseEnded{"no answer from the server for " + std::to_string(int(giveUp)) +
                             " s: lease presumed lost"};
        backoff(delay);
        delay = std::min(delay, 1000);  // notice the server's return within a second
    }
    throw LeaseEnded{"worker stopping"};
}

void WorkerService::runLease(ServerClient& client, const nlohmann::json& lease) {
    const std::string leaseId = lease.value("id", "");
    const std::string jobId = lease["job"].value("id", "");
    LeaseKeeper keeper{leaseId, jobId, lease.value("ttlSeconds", 30.0), Clock::now()};
    const bool resumes = lease.contains("checkpoint") && lease["checkpoint"].is_object();
    const int startPass = resumes ? lease["checkpoint"].value("passes", 0) : 0;
    log::info("worker", "leased a job", {{"job", jobId}, {"lease", leaseId}, {"worker", m_workerId},
                                         {"startPass", startPass}, {"leaseSeconds", keeper.leaseSeconds}});
    // While the lease lives, no call may block for long; the defaults come back after it.
    const double defaultCallSeconds = client.timeouts().callSeconds;
    client.setCallSeconds(std::min(defaultCallSeconds, callSecondsFor(keeper.leaseSeconds)));
    struct RestoreTimeout {
        ServerClient& c;
        double s;
        ~RestoreTimeout() { c.setCallSeconds(s); }
    } restoreTimeout{client, defaultCallSeconds};
    const log::Fields ids = {{"job", jobId}, {"lease", leaseId}};
    const std::filesystem::path tmp = m_options.cacheDir / "tmp";
    try {
        const RenderSettings settings = RenderSettings::fromJson(lease["job"]["settings"]);
        const std::string bytes = sceneBytes(client, lease["scene"]);
        const Scene scene = loadSceneFromMemory({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}, {},
                                                loadOptionsFor(settings));  // posed for time/animation
        Renderer renderer(scene, settings);

        // Resume: the sums and pass count of the checkpoint, so passes continue from there.
        if (resumes) {
            const Reply r = client.get(lease["checkpoint"].value("url", ""));
            CheckpointHeader header;
            if (r.status == 200 && checkCheckpoint(r.body, settings.width, settings.height, settings.passes, &header).empty()) {
                renderer.restore(decodeCheckpoint(r.body));
                log::info("worker", "resuming from pass " + std::to_string(renderer.passes()),
                          {{"job", jobId}, {"lease", leaseId}, {"pass", renderer.passes()}});
            } else {
                log::warn("worker", "checkpoint unavailable, starting from pass 0",
                          {{"job", jobId}, {"lease", leaseId}, {"status", r.status}});
            }
        }

        TileSender tiles(uint32_t(settings.width), uint32_t(settings.height),
                         {uint32_t(m_options.tileSize), float(m_options.tileThreshold), m_options.previewEverySeconds});
        const auto start = Clock::now();
        auto lastCheckpoint = Clock::now();
        auto nextPreview = Clock::now();
        std::optional<double> estimate;
        while (renderer.passes() < settings.passes && !m_stop) {
            const auto passStart = Clock::now();
            const uint64_t photonsBefore = renderer.stats().photonsEmitted;
            renderer.renderPass();
            const uint64_t photons = renderer.stats().photonsEmitted - photonsBefore;  // waits for the pass
            const int passes = renderer.passes();
            estimate.reset();
            if (passes >= 2) {
                const float e = renderer.errorEstimate();
                if (std::isfinite(e)) estimate = e;
            }
            const double passSeconds = secondsSince(passStart);
            std::optional<double> photonRate;
            if (renderer.usesPhotons() && passSeconds > 0) photonRate = double(photons) / passSeconds;
            const Reply hb = keepLease(client, keeper, {passes, estimate, passSeconds, photonRate});
            if (hb.status == 200) sendTiles(tiles, client, leaseId, renderer, false);
            if (hb.status == 200 && Clock::now() >= nextPreview) {
                writePng(tmp / "preview.png", renderer.displayImage());
                const Reply p = client.putPreview(leaseId, readFile(tmp / "preview.png"));
                double wait = m_options.previewEverySeconds;
                if (p.status == 429) wait = std::max(wait, p.retryAfter.empty() ? 1.0 : std::atof(p.retryAfter.c_str()));
                nextPreview = Clock::now() + std::chrono::milliseconds(int64_t(wait * 1000));
            }
            if (hb.status == 200 && passes < settings.passes &&
                secondsSince(lastCheckpoint) >= m_options.checkpointEverySeconds) {
                const Reply c = client.putCheckpoint(leaseId, encodeCheckpoint(renderer.checkpoint()));
                if (c.status == 200) lastCheckpoint = Clock::now();
            }
            if (settings.targetError > 0 && passes >= 4 && passes % 2 == 0 && estimate &&
                *estimate <= settings.targetError)
                break;
            if (settings.timeLimit > 0 && secondsSince(start) >= settings.timeLimit) break;
        }
        if (m_stop) {
            // Stopping mid-job: leave a checkpoint so the next worker resumes here.
            client.putCheckpoint(leaseId, encodeCheckpoint(renderer.checkpoint()));
            throw LeaseEnded{"worker stopping"};
        }

        sendTiles(tiles, client, leaseId, renderer, true);  // the final state of every tile

        // The result, retried while the server is away.
        const ImageMetadata metadata = {{"sceneHash", scene.contentHash},
                                        {"settings", settings.toJson().dump()},
                                        {"passes", std::to_string(renderer.passes())},
                                        {"job", jobId}};
        writeExr(tmp / "result.exr", renderer.image(), metadata);
        writePng(tmp / "result.png", renderer.displayImage(), metadata);
        nlohmann::json summary = {{"passes", renderer.passes()}};
        summary["errorEstimate"] = estimate ? nlohmann::json(*estimate) : nlohmann::json();
        const std::string exr = readFile(tmp / "result.exr"), png = readFile(tmp / "result.png");
        int delay = 250;
        for (int attempt = 0; attempt < 12 && !m_stop; ++attempt) {
            const Reply r = client.putResult(leaseId, exr, png, summary);
            if (r.status == 204) {
                log::info("worker", "job done after " + std::to_string(renderer.passes()) + " passes",
                          {{"job", jobId}, {"lease", leaseId}, {"passes", renderer.passes()}});
                return;
            }
            if (r.status >= 400 && r.status < 500)
                throw LeaseEnded{"result: HTTP " + std::to_string(r.status), r.status};
            backoff(delay);
        }
        log::error("worker", "could not upload the result", ids);
    } catch (const LeaseEnded& e) {
        log::info("worker", "job stopped (" + e.why + ")", {{"job", jobId}, {"lease", leaseId}, {"status", e.status}});
    } catch (const std::exception& e) {
        // A bad scene, settings or a GL failure: the server retries it elsewhere up to its limit.
        log::error("worker", std::string("job failed: ") + e.what(), ids);
        client.fail(leaseId, std::string(e.what()).substr(0, 1900));
    }
}

}  // namespace pf::service
