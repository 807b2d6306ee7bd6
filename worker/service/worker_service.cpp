#include "service/worker_service.h"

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
#include "render_settings.h"
#include "scene/gltf_loader.h"
#include "service/checkpoint_codec.h"
#include "service/server_client.h"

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

// The lease ended on the server's side: cancelled, expired, moved on, deleted.
struct LeaseEnded {
    std::string why;
};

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
            log::info("worker: registered as " + m_workerId + " with " + m_options.serverUrl);
            return true;
        }
        if (r.status == 401 || r.status == 403) {
            log::error("worker: the server refused the worker token (HTTP " + std::to_string(r.status) + ")");
            return false;
        }
        log::warn("worker: cannot register (" + (r.status ? "HTTP " + std::to_string(r.status) : "no answer") +
                  "), retrying");
        backoff(delay);
    }
    return false;
}

int WorkerService::run() {
    auto contextOptions = gl::EglContext::optionsFromEnvironment();
    if (m_options.eglDevice >= 0) contextOptions.device = m_options.eglDevice;
    contextOptions.requireHardware = m_options.requireGpu;
    auto context = gl::EglContext::create(contextOptions);  // ContextError on a software renderer with --require-gpu
    const gl::DeviceInfo& device = context->info();
    log::info("worker: rendering on " + device.describe());

    ServerClient client(m_options.serverUrl, m_options.token, m_options.caCertFile);
    const nlohmann::json registration = {{"name", m_options.name},
                                         {"eglDevice", device.platform + ":" + std::to_string(device.index)},
                                         {"glRenderer", device.renderer},
                                         {"software", device.software}};
    if (!registerWithServer(client, registration)) return m_stop ? 0 : 1;

    int jobs = 0, delay = 250;
    while (!m_stop && (m_options.maxJobs == 0 || jobs < m_options.maxJobs)) {
        const Reply r = client.requestLease(m_workerId, m_options.pollSeconds);
        if (r.status == 204) {
            delay = 250;
            continue;
        }
        if (r.status == 200) {
            delay = 250;
            runLease(client, r.json());
            ++jobs;
            continue;
        }
        if (r.status == 422) {  // the server forgot us (a new data directory): register again
            if (!registerWithServer(client, registration)) return 1;
            continue;
        }
        if (r.status == 401 || r.status == 403) {
            log::error("worker: the server refused the worker token");
            return 1;
        }
        log::warn("worker: lease request failed (" + (r.status ? "HTTP " + std::to_string(r.status) : "no answer") +
                  "), backing off");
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

void WorkerService::runLease(ServerClient& client, const nlohmann::json& lease) {
    const std::string leaseId = lease.value("id", "");
    const std::string jobId = lease["job"].value("id", "");
    log::info("worker: lease " + leaseId + " for job " + jobId);
    const std::filesystem::path tmp = m_options.cacheDir / "tmp";
    try {
        const RenderSettings settings = RenderSettings::fromJson(lease["job"]["settings"]);
        const std::string bytes = sceneBytes(client, lease["scene"]);
        const Scene scene = loadSceneFromMemory({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}, {});
        Renderer renderer(scene, settings);

        // Resume: the sums and pass count of the checkpoint, so passes continue from there.
        if (lease.contains("checkpoint") && lease["checkpoint"].is_object()) {
            const Reply r = client.get(lease["checkpoint"].value("url", ""));
            CheckpointHeader header;
            if (r.status == 200 && checkCheckpoint(r.body, settings.width, settings.height, settings.passes, &header).empty()) {
                renderer.restore(decodeCheckpoint(r.body));
                log::info("worker: job " + jobId + ": resuming from pass " + std::to_string(renderer.passes()));
            } else {
                log::warn("worker: job " + jobId + ": checkpoint unavailable, starting from pass 0");
            }
        }

        const auto start = Clock::now();
        auto lastCheckpoint = Clock::now();
        auto nextPreview = Clock::now();
        int heartbeatFailures = 0;
        std::optional<double> estimate;
        while (renderer.passes() < settings.passes && !m_stop) {
            renderer.renderPass();
            const int passes = renderer.passes();
            estimate.reset();
            if (passes >= 2) {
                const float e = renderer.errorEstimate();
                if (std::isfinite(e)) estimate = e;
            }
            // Heartbeat: progress out, cancellation in. Keep rendering while the server is away.
            const Reply hb = client.heartbeat(leaseId, passes, estimate);
            if (hb.status == 200 && hb.json().value("cancel", false)) throw LeaseEnded{"cancelled"};
            if (hb.status == 404 || hb.status == 409 || hb.status == 410)
                throw LeaseEnded{"heartbeat: HTTP " + std::to_string(hb.status)};
            heartbeatFailures = hb.status == 200 ? 0 : heartbeatFailures + 1;
            if (heartbeatFailures > 0) log::warn("worker: heartbeat failed, continuing");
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
                log::info("worker: job " + jobId + " done after " + std::to_string(renderer.passes()) + " passes");
                return;
            }
            if (r.status >= 400 && r.status < 500) throw LeaseEnded{"result: HTTP " + std::to_string(r.status)};
            backoff(delay);
        }
        log::error("worker: job " + jobId + ": could not upload the result");
    } catch (const LeaseEnded& e) {
        log::info("worker: job " + jobId + ": stopped (" + e.why + ")");
    } catch (const std::exception& e) {
        // A bad scene, settings or a GL failure: the server retries it elsewhere up to its limit.
        log::error("worker: job " + jobId + " failed: " + e.what());
        client.fail(leaseId, std::string(e.what()).substr(0, 1900));
    }
}

}  // namespace pf::service
