// Progressive tiles (api/openapi.yaml: TileSet). A worker posts the tiles that changed
// after a pass on its live lease (404/409/410 like the preview, 429 faster than the
// preview interval); the body is checked strictly (api/tile_set.h: 400
// for anything malformed or lying, 413 for more than the image holds), the tiles are
// stored (store/tile_store.h) and one `tiles` event announces them. A client reads
// every tile newer than the version it has in one request: GET .../tiles?since=V.
#include <chrono>
#include <cstdlib>
#include <memory>

#include "handlers/api_error.h"
#include "handlers/lease_rate_limit.h"
#include "handlers/worker_scope.h"
#include "router.h"
#include "api/tile_set.h"
#include "store/ids.h"
#include "store/tile_store.h"

namespace pf::server {
namespace {

// The tile state of one server: the store and the per-lease rate limit.
struct Tiles {
    Tiles(const FileStore& files, const Clock& clock)
        : store(files), rate(clock, api::ErrorCode::kTooManyTiles, "tile uploads") {}
    TileStore store;
    LeaseRateLimit rate;
};

// The job's image size and pass limit, from its settings.
struct Frame {
    uint32_t width = 0, height = 0, passes = 0;
};

Frame frameOf(const JobRecord& job) {
    return {uint32_t(std::max(0, job.settings.value("width", 0))),
            uint32_t(std::max(0, job.settings.value("height", 0))), uint32_t(std::max(0, job.passesTotal))};
}

void postTiles(Context& ctx, Tiles& tiles, const httplib::Request& req, httplib::Response& res) {
    const std::string leaseId = heldLeaseId(ctx, req);
    std::string jobId;
    requireLive(ctx.jobs.check(leaseId, &jobId));
    const auto job = ctx.jobs.job(jobId);
    if (!job) throw ApiError(404, ErrorCode::kNotFound, "no such lease");
    const Frame frame = frameOf(*job);
    api::TileSetHeader header;
    std::vector<api::TileRecord> records;
    const api::TileCheck check =
        api::checkTileSet(req.body, frame.width, frame.height, frame.passes, &header, &records);
    if (!check) throw ApiError(check.status, check.code, check.message);
    tiles.rate.admit(leaseId, ctx.config.previewMinIntervalMs, res);
    ctx.uploadBytes += req.body.size();
    LeaseStatus status = LeaseStatus::kOk;
    tiles.store.put(jobId, header, records, [&](uint32_t version) {
        nlohmann::json list = nlohmann::json::array();
        for (const auto& r : records) list.push_back({r.tx, r.ty});
        status = ctx.jobs.recordTiles(
            leaseId, {{"pass", header.pass},
                      {"version", version},
                      {"tileSize", header.tileSize},
                      {"width", frame.width},
                      {"height", frame.height},
                      {"tiles", list},
                      {"url", "/api/v1/jobs/" + jobId + "/tiles?since=" + std::to_string(version - 1)}});
    });
    if (status == LeaseStatus::kUnknown) {  // the job was deleted meanwhile: its tiles go too
        ctx.files.removeJob(jobId);
        tiles.store.forget(jobId);
    }
    requireLive(status);
    res.status = 204;
}

void getTiles(Context& ctx, Tiles& tiles, const httplib::Request& req, httplib::Response& res) {
    const std::string id = pathId(req, 1, isJobId, "job");
    const auto job = ctx.jobs.job(id);
    if (!job || !ctx.caller(req).owns(job->owner))
        throw ApiError(404, ErrorCode::kNotFound, "no such job", {{"id", id}});
    uint32_t since = 0;
    if (req.has_param("since")) {
        const std::string text = req.get_param_value("since");
        char* end = nullptr;
        const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
        if (text.empty() || *end || text[0] == '-' || v > 0xffffffffull)
            throw ApiError(400, ErrorCode::kInvalidParameter, "since must be a tile version (a non-negative integer)",
                           {{"parameter", "since"}});
        since = uint32_t(v);
    }
    const Frame frame = frameOf(*job);
    res.set_header("Cache-Control", "no-store");
    res.set_content(tiles.store.since(id, frame.width, frame.height, since), "application/octet-stream");
}

}  // namespace

void registerTileRoutes(Router& router) {
    Context& ctx = router.context();
    auto tiles = std::make_shared<Tiles>(ctx.files, ctx.clock);
    router.add("POST", "/api/v1/leases/{id}/tiles", Scope::kWorker,
               [&ctx, tiles](const auto& req, auto& res) { postTiles(ctx, *tiles, req, res); });
    router.add("GET", "/api/v1/jobs/{id}/tiles", Scope::kClient,
               [&ctx, tiles](const auto& req, auto& res) { getTiles(ctx, *tiles, req, res); });
}

}  // namespace pf::server
