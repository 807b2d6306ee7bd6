#include "service/interactive_lease.h"

#include <cmath>
#include <numeric>

#include "api/tile_set.h"
#include "common/log.h"
#include "render/renderer.h"
#include "render/tile_packer.h"
#include "scene/camera_selection.h"

namespace pf::service {
namespace {

void throwIfLeaseEnded(const api::Reply& r, const char* what) {
    if (r.status == 404 || r.status == 409 || r.status == 410)
        throw LeaseEnded(std::string(what) + ": HTTP " + std::to_string(r.status), r.status);
}

// The client's camera in the scene as loaded: its pose (file coordinates; none: the
// settings' own) moved into the render frame of the load, which stays put (re-centring
// would mean a new upload), and its field of view.
Camera cameraFor(const Scene& scene, const RenderSettings& settings, const api::InteractiveCamera& c) {
    Camera camera = selectCamera(scene, settings.camera, float(settings.width) / float(settings.height),
                                 c.cameraTransform ? c.cameraTransform : settings.cameraTransform);
    if (c.yfov) camera.yfov = float(*c.yfov);
    return camera;
}

}  // namespace

void runInteractiveLease(const api::Lease& lease, const Scene& scene, const RenderSettings& settings,
                         api::WorkerApi& api, const Clock& clock, const std::atomic<bool>& stop, LeaseKeeper& keeper,
                         const InteractiveOptions& options) {
    const std::string& leaseId = lease.id;
    Renderer renderer(scene, settings);
    int view = 0;
    // Taking over: start from the newest camera, not the settings'.
    if (lease.interactive && lease.interactive->version > 0) {
        renderer.setCamera(cameraFor(scene, settings, *lease.interactive));
        view = lease.interactive->version;
    }
    {
        // Where the view starts, in the file's coordinates, for the client's orbit.
        glm::dmat4 m(renderer.camera().worldFromCamera);
        m[3] = glm::dvec4(scene.inFile(glm::vec3(renderer.camera().worldFromCamera[3])), 1.0);
        nlohmann::json pose = nlohmann::json::array();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) pose.push_back(m[c][r]);
        const glm::dvec3 lo = scene.inFile(scene.bounds.min), hi = scene.inFile(scene.bounds.max);
        throwIfLeaseEnded(api.putView(leaseId, {{"cameraTransform", pose},
                                                {"yfov", renderer.camera().yfov},
                                                {"boundsMin", {lo.x, lo.y, lo.z}},
                                                {"boundsMax", {hi.x, hi.y, hi.z}}}),
                          "view");
    }
    TilePacker packer(uint32_t(settings.width), uint32_t(settings.height), uint32_t(options.tileSize));
    std::vector<uint32_t> everyTile(packer.tileCount());
    std::iota(everyTile.begin(), everyTile.end(), 0u);
    const int64_t heartbeatMs = int64_t(keeper.leaseSeconds() * 1000 / 4);
    int64_t lastBeat = clock.nowMs();
    log::info("worker", "interactive job: waiting for the client's camera",
              {{"job", lease.job.id}, {"lease", leaseId}, {"view", view}});

    while (!stop) {
        const bool refining = renderer.passes() < settings.passes;
        const api::Reply r = api.getCamera(leaseId, view, refining ? 0 : 1);
        throwIfLeaseEnded(r, "camera");
        if (r.status == 200) {
            const api::InteractiveCamera c = api::InteractiveCamera::fromJson(r.json());
            if (c.version > view) {
                renderer.setCamera(cameraFor(scene, settings, c));
                view = c.version;
            }
            for (const auto& p : c.picks) {
                const auto hit = renderer.pick(p.x, p.y);
                nlohmann::json answer = {{"id", p.id}, {"hit", nullptr}};
                if (hit) {
                    const glm::dvec3 file = scene.inFile(*hit);
                    answer["hit"] = {file.x, file.y, file.z};
                }
                throwIfLeaseEnded(api.postPick(leaseId, answer), "pick");
            }
        } else if (r.status != 204 && !refining) {
            waitUnlessStopped(clock, stop, 200);  // the server is away: do not spin
        }
        if (renderer.passes() < settings.passes) {
            const int64_t passStart = clock.nowMs();
            const uint64_t photonsBefore = renderer.stats().photonsEmitted;
            renderer.renderPass();
            const RenderStats stats = renderer.stats();
            packer.measure(renderer.resolvedMean());
            const api::TileSetHeader header{packer.width(), packer.height(), packer.tileSize(),
                                            uint32_t(renderer.passes()), uint32_t(everyTile.size()), 0, uint32_t(view)};
            throwIfLeaseEnded(api.postFrame(leaseId, api::encodeTileHeader(header) + packer.take(everyTile)), "frame");
            const double passSeconds = double(clock.nowMs() - passStart) / 1000.0;
            std::optional<double> photonRate;
            if (renderer.usesPhotons() && passSeconds > 0)
                photonRate = double(stats.photonsEmitted - photonsBefore) / passSeconds;
            keeper.keep({renderer.passes(), std::nullopt, passSeconds, photonRate});
            lastBeat = clock.nowMs();
        } else if (clock.nowMs() - lastBeat >= heartbeatMs) {
            keeper.keep({renderer.passes(), std::nullopt, std::nullopt, std::nullopt});
            lastBeat = clock.nowMs();
        }
    }
    throw LeaseEnded("worker stopping (interactive jobs are not checkpointed)");
}

}  // namespace pf::service
