#include "service/interactive_lease.h"

#include <algorithm>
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
// would mean a new upload), and its field of view (none: the settings' own).
Camera cameraFor(const Scene& scene, const RenderSettings& settings, const api::InteractiveCamera& c) {
    Camera camera = selectCamera(scene, settings.camera, float(settings.width) / float(settings.height),
                                 c.cameraTransform ? c.cameraTransform : settings.cameraTransform);
    if (c.yfov) camera.yfov = float(*c.yfov);
    else if (settings.yfov) camera.yfov = float(*settings.yfov);
    return camera;
}

// Every tile of a full-size image as one tile set (api/tile_set.h), on the CPU: the
// coarse frame is small work next to its pass.
std::string tileSetOf(const Image& image, uint32_t tileSize, uint32_t pass, uint32_t view) {
    const uint32_t w = uint32_t(image.width), h = uint32_t(image.height);
    const uint32_t across = api::tilesAcross(w, tileSize), down = api::tilesAcross(h, tileSize);
    std::string out = api::encodeTileHeader({w, h, tileSize, pass, across * down, 0, view});
    for (uint32_t ty = 0; ty < down; ++ty)
        for (uint32_t tx = 0; tx < across; ++tx) {
            const uint32_t tw = std::min(tileSize, w - tx * tileSize), th = std::min(tileSize, h - ty * tileSize);
            out += api::encodeTileRecordHeader(tx, ty, tw, th);
            const size_t start = out.size();
            out.resize(start + api::tileDataBytes(tw, th), '\0');
            auto* halfs = reinterpret_cast<unsigned char*>(out.data() + start);
            size_t k = 0;
            for (uint32_t y = 0; y < th; ++y)
                for (uint32_t x = 0; x < tw; ++x)
                    for (int c = 0; c < 3; ++c, ++k) {
                        const float v = image.rgb[3 * (size_t(ty * tileSize + y) * w + tx * tileSize + x) + size_t(c)];
                        const uint16_t half = api::floatToHalf(std::isfinite(v) ? v : 0.0f);
                        halfs[2 * k] = uint8_t(half & 0xff);
                        halfs[2 * k + 1] = uint8_t(half >> 8);
                    }
        }
    return out;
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
            bool moved = false;
            if (c.version > view) {
                renderer.setCamera(cameraFor(scene, settings, c));
                view = c.version;
                moved = true;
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
            // The coarse frame at once, then the camera again: a drag streams these.
            if (moved && (!renderer.usesPhotons() || renderer.photonPasses() > 0)) {
                const Image coarse = renderer.preview(options.previewFactor);
                throwIfLeaseEnded(
                    api.postFrame(leaseId, tileSetOf(coarse, uint32_t(options.tileSize), 0, uint32_t(view))), "frame");
                if (clock.nowMs() - lastBeat >= heartbeatMs) {
                    keeper.keep({renderer.passes(), std::nullopt, std::nullopt, std::nullopt});
                    lastBeat = clock.nowMs();
                }
                continue;
            }
        } else if (r.status != 204 && !refining) {
            waitUnlessStopped(clock, stop, 200);  // the server is away: do not spin
        }
        if (renderer.passes() < settings.passes) {
            const int64_t passStart = clock.nowMs();
            const uint64_t photonsBefore = renderer.stats().photonsEmitted;
            // A newer camera stops the pass (the loop's next poll applies it).
            const auto newerCamera = [&] {
                const api::Reply c = api.getCamera(leaseId, view, 0);
                return c.status == 200 && api::InteractiveCamera::fromJson(c.json()).version > view;
            };
            if (!renderer.renderPassUnless(newerCamera, uint32_t(std::max(1, options.cameraChecksPerPass)))) continue;
            const RenderStats stats = renderer.stats();
            packer.measure(renderer.resolvedMean());
            const api::TileSetHeader header{packer.width(), packer.height(), packer.tileSize(),
                                            uint32_t(renderer.passes()), uint32_t(everyTile.size()), 0, uint32_t(view)};
            throwIfLeaseEnded(api.postFrame(leaseId, api::encodeTileHeader(header) + packer.take(everyTile)), "frame");
            const double passSeconds = double(clock.nowMs() - passStart) / 1000.0;
            std::optional<double> photonRate;
            if (renderer.usesPhotons() && stats.photonsEmitted > photonsBefore && passSeconds > 0)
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
