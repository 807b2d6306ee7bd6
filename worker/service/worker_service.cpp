#include "image/environment_image.h"
#include "service/worker_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "api/render_settings.h"
#include "api/stop_rule.h"
#include "common/clock.h"
#include "common/error.h"
#include "common/log.h"
#include "gl/egl_context.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "render/settings_pose.h"
#include "scene/gltf_loader.h"
#include "service/checkpoint_codec.h"
#include "service/interactive_lease.h"
#include "service/tile_sender.h"
#include "service/worker_loop.h"

namespace pf::service {
namespace {

std::string readFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// One lease on the GPU: the scene, the checkpoint to resume from, the passes with
// their heartbeats, tiles, previews and checkpoints, the stop rule, the result.
class RenderLease final : public LeaseRunner {
public:
    RenderLease(const WorkerOptions& options, api::WorkerApi& api, const Clock& clock, const std::atomic<bool>& stop)
        : m_options(options), m_api(api), m_clock(clock), m_stop(stop) {}

    void run(const api::Lease& lease, LeaseKeeper& keeper) override;

private:
    double secondsSince(int64_t ms) const { return double(m_clock.nowMs() - ms) / 1000.0; }
    // Progressive tiles after a pass (tile_sender.h); throws when the lease ended.
    void sendTiles(TileSender& tiles, const std::string& leaseId, Renderer& renderer, bool final) {
        const int status = tiles.afterPass(renderer, m_api, leaseId, renderer.passes(), final);
        if (status == 404 || status == 409 || status == 410)
            throw LeaseEnded("tiles: HTTP " + std::to_string(status), status);
    }

    const WorkerOptions& m_options;
    api::WorkerApi& m_api;
    const Clock& m_clock;
    const std::atomic<bool>& m_stop;
};

void RenderLease::run(const api::Lease& lease, LeaseKeeper& keeper) {
    const std::string& leaseId = lease.id;
    const std::string& jobId = lease.job.id;
    const std::filesystem::path tmp = m_options.cacheDir / "tmp";
    const RenderSettings settings = RenderSettings::fromJson(lease.job.settings);
    const std::string bytes = sceneBytes(m_api, m_clock, m_stop, m_options.cacheDir, lease.scene);
    Scene scene = loadSceneFromMemory({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}, {},
                                      loadOptionsFor(settings));  // posed for time/animation
    applyEnvironmentSettings(scene, settings, EnvironmentFiles::kRefused);  // a colour only
    if (lease.interactive) {
        runInteractiveLease(lease, scene, settings, m_api, m_clock, m_stop, keeper, {m_options.tileSize});
        return;
    }
    Renderer renderer(scene, settings);

    // Resume: the sums and pass count of the checkpoint, so passes continue from there.
    if (lease.checkpoint) {
        const api::Reply r = m_api.get(lease.checkpoint->url);
        api::CheckpointHeader header;
        if (r.status == 200 &&
            api::checkCheckpoint(r.body, settings.width, settings.height, settings.passes, &header).empty()) {
            renderer.restore(decodeCheckpoint(r.body));
            log::info("worker", "resuming from pass " + std::to_string(renderer.passes()),
                      {{"job", jobId}, {"lease", leaseId}, {"pass", renderer.passes()}});
        } else {
            log::warn("worker", "checkpoint unavailable, starting from pass 0",
                      {{"job", jobId}, {"lease", leaseId}, {"status", r.status}});
        }
    }

    TileSender tiles(uint32_t(settings.width), uint32_t(settings.height),
                     {uint32_t(m_options.tileSize), float(m_options.tileThreshold), m_options.previewEverySeconds},
                     m_clock);
    const int64_t start = m_clock.nowMs();
    int64_t lastCheckpoint = start, nextPreview = start;
    std::optional<double> estimate;
    while (renderer.passes() < settings.passes && !m_stop) {
        const int64_t passStart = m_clock.nowMs();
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
        // Only a pass that traced a photon map has a rate (the others reuse one).
        if (renderer.usesPhotons() && photons > 0 && passSeconds > 0) photonRate = double(photons) / passSeconds;
        const api::Reply hb = keeper.keep({passes, estimate, passSeconds, photonRate});
        if (hb.status == 200) sendTiles(tiles, leaseId, renderer, false);
        if (hb.status == 200 && m_clock.nowMs() >= nextPreview) {
            writePng(tmp / "preview.png", renderer.displayImage());
            const api::Reply p = m_api.putPreview(leaseId, readFile(tmp / "preview.png"));
            double wait = m_options.previewEverySeconds;
            if (p.status == 429) wait = std::max(wait, p.retryAfter.empty() ? 1.0 : std::atof(p.retryAfter.c_str()));
            nextPreview = m_clock.nowMs() + int64_t(wait * 1000);
        }
        if (hb.status == 200 && passes < settings.passes &&
            secondsSince(lastCheckpoint) >= m_options.checkpointEverySeconds) {
            const api::Reply c = m_api.putCheckpoint(leaseId, encodeCheckpoint(renderer.checkpoint()));
            if (c.status == 200) lastCheckpoint = m_clock.nowMs();
        }
        if (api::stopAfterPass(settings, passes, estimate, secondsSince(start)) != api::StopReason::kNone) break;
    }
    if (m_stop) {
        // Stopping mid-job: leave a checkpoint so the next worker resumes here.
        m_api.putCheckpoint(leaseId, encodeCheckpoint(renderer.checkpoint()));
        throw LeaseEnded("worker stopping");
    }

    sendTiles(tiles, leaseId, renderer, true);  // the final state of every tile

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
        const api::Reply r = m_api.putResult(leaseId, exr, png, summary);
        if (r.status == 204) {
            log::info("worker", "job done after " + std::to_string(renderer.passes()) + " passes",
                      {{"job", jobId}, {"lease", leaseId}, {"passes", renderer.passes()}});
            return;
        }
        if (r.status >= 400 && r.status < 500) throw LeaseEnded("result: HTTP " + std::to_string(r.status), r.status);
        backoff(m_clock, m_stop, delay);
    }
    log::error("worker", "could not upload the result", {{"job", jobId}, {"lease", leaseId}});
}

}  // namespace

WorkerService::WorkerService(WorkerOptions options) : m_options(std::move(options)) {
    if (m_options.cacheDir.empty()) m_options.cacheDir = std::filesystem::temp_directory_path() / "photonfarm-worker";
    std::filesystem::create_directories(m_options.cacheDir / "scenes");
    std::filesystem::create_directories(m_options.cacheDir / "tmp");
}

int WorkerService::run() {
    auto contextOptions = gl::EglContext::optionsFromEnvironment();
    if (m_options.eglDevice >= 0) contextOptions.device = m_options.eglDevice;
    contextOptions.requireHardware = m_options.requireGpu;
    auto context = gl::EglContext::create(contextOptions);  // ContextError on a software renderer with --require-gpu
    const gl::DeviceInfo& device = context->info();
    log::info("worker", "rendering on " + device.describe());

    api::ServerClient client(m_options.serverUrl, m_options.token, m_options.caCertFile);
    const api::WorkerRegistration registration{m_options.name, device.platform + ":" + std::to_string(device.index),
                                               device.renderer, device.software};
    const SystemClock wall;
    const SteadyClock steady;
    RenderLease renderLease(m_options, client, steady, m_stop);
    WorkerLoop loop(client, wall, steady, m_stop, {m_options.serverUrl, m_options.pollSeconds, m_options.maxJobs});
    return loop.run(registration, renderLease);
}

}  // namespace pf::service
