// Batches (api/openapi.yaml: BatchCreate, Batch, BatchList, BatchResults): one request
// queues one job per frame — every camera of the scene, a list of camera indices, a
// list of camera-to-world transforms, or the frames of a glTF animation — each with the
// batch's settings plus that frame's override (camera | cameraTransform | time and
// animation), validated like a job's. The batch's state, counts and progress are
// derived from its jobs; its events stream one "frame" event per frame state change
// and a "progress" event after each; results are a JSON listing or one stored zip of
// every finished frame's EXR, streamed one file at a time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "api/events.h"
#include "api/job_contract.h"
#include "api/paths.h"
#include "handlers/api_error.h"
#include "handlers/event_stream.h"
#include "handlers/job_requests.h"
#include "router.h"
#include "scene/gltf_loader.h"
#include "store/ids.h"
#include "store/stored_zip.h"

namespace pf::server {
namespace {

void refuseTooMany(Context& ctx, size_t frames) {
    if (frames > size_t(ctx.config.maxBatchFrames))
        throw ApiError(422, ErrorCode::kTooManyFrames,
                       "a batch may have at most " + std::to_string(ctx.config.maxBatchFrames) + " frames",
                       {{"pointer", "/frames"}, {"limit", ctx.config.maxBatchFrames}, {"frames", frames}});
    if (frames == 0) throw ApiError(422, ErrorCode::kNoFrames, "the batch has no frames", {{"pointer", "/frames"}});
}

// Each frame's settings override: {"camera": i} | {"cameraTransform": [16]} |
// {"time": t, "animation": index}.
// The animations of a stored scene, read by the engine's loader (the scene was
// validated when it was uploaded, so a failure here is the server's own: 500).
std::vector<AnimationInfo> sceneAnimations(Context& ctx, const SceneRecord& scene) {
    const auto bytes = ctx.files.read(ctx.files.sceneFile(scene.id, scene.format));
    if (!bytes) throw std::runtime_error("batches: the file of scene " + scene.id + " is missing");
    LoadOptions options;
    options.maxFileBytes = std::max(ctx.config.maxUploadBytes, ctx.config.maxUnpackedBytes);
    return loadSceneFromMemory({reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size()}, {}, options)
        .animations;
}

// Each frame's settings override of a FrameSpec already read (api/job_contract.h), as
// the scene allows: {"camera": i} | {"cameraTransform": [16]} | {"time": t, "animation": index}.
std::vector<nlohmann::json> frameOverrides(Context& ctx, const api::FrameSpec& frames, const SceneRecord& scene) {
    std::vector<nlohmann::json> out;
    if (frames.cameras) {
        if (frames.cameras->all) {
            if (scene.cameras == 0)
                throw ApiError(422, ErrorCode::kNoCameras, "the scene has no cameras; list transforms instead",
                               {{"pointer", "/frames/cameras"}});
            refuseTooMany(ctx, size_t(scene.cameras));
            for (int i = 0; i < scene.cameras; ++i) out.push_back({{"camera", i}});
            return out;
        }
        const std::vector<int64_t>& indices = frames.cameras->indices;
        refuseTooMany(ctx, indices.size());
        for (size_t i = 0; i < indices.size(); ++i) {
            const std::string pointer = "/frames/cameras/" + std::to_string(i);
            if (indices[i] < 0 || indices[i] >= scene.cameras)
                throw ApiError(422, ErrorCode::kUnknownCamera,
                               pointer + ": the scene has " + std::to_string(scene.cameras) + " camera(s)",
                               {{"pointer", pointer}, {"cameras", scene.cameras}});
            out.push_back({{"camera", indices[i]}});
        }
        return out;
    }
    if (frames.transforms) {
        refuseTooMany(ctx, frames.transforms->size());
        for (const api::FrameSpec::Transform& m : *frames.transforms) out.push_back({{"cameraTransform", m}});
        return out;
    }
    const api::FrameSpec::Animation& a = *frames.animation;
    const int index = a.indexOrAll();
    // The scene's own animations: the index must name one, and start/end default to
    // the span of the one chosen (of all of them for -1).
    const std::vector<AnimationInfo> animations = sceneAnimations(ctx, scene);
    if (animations.empty())
        throw ApiError(422, ErrorCode::kNoAnimations, "the scene has no animations; list transforms instead",
                       {{"pointer", "/frames/animation"}});
    if (index >= int(animations.size()))
        throw ApiError(422, ErrorCode::kUnknownAnimation,
                       "/frames/animation/index: the scene has " + std::to_string(animations.size()) + " animation(s)",
                       {{"pointer", "/frames/animation/index"}, {"animations", animations.size()}});
    double spanStart = animations[std::max(index, 0)].start, spanEnd = animations[std::max(index, 0)].end;
    if (index < 0)
        for (const auto& anim : animations) {
            spanStart = std::min(spanStart, anim.start);
            spanEnd = std::max(spanEnd, anim.end);
        }
    const double start = a.start.value_or(spanStart), end = a.end.value_or(spanEnd), fps = a.fps;
    if (fps <= 0 || end < start)
        throw ApiError(422, ErrorCode::kOutOfRange, "/frames/animation needs fps > 0 and end >= start",
                       {{"pointer", "/frames/animation"}});
    // Frames at start, start + 1/fps, ... up to end (a hair of slack for rounding).
    const double count = std::floor((end - start) * fps + 1e-9) + 1;
    if (count > double(ctx.config.maxBatchFrames)) refuseTooMany(ctx, size_t(ctx.config.maxBatchFrames) + 1);
    for (int i = 0; i < int(count); ++i) out.push_back({{"time", start + double(i) / fps}, {"animation", index}});
    return out;
}

api::Batch batchView(Context& ctx, const BatchRecord& b, bool withJobs) {
    const BatchSummary s = ctx.jobs.summary(b.id);
    const int64_t end = s.finishedMs ? *s.finishedMs : ctx.clock.nowMs();
    api::Batch out;
    out.id = b.id;
    out.name = b.name;
    out.scene = b.sceneId;
    out.state = s.state;
    out.priority = b.priority;
    out.labels = b.labels.get<api::Labels>();
    out.owner = b.owner;
    out.settings = b.settings;
    out.frames = b.frames;
    out.counts = s.counts;
    out.passes = s.passesDone;
    out.passesTotal = s.passesTotal;
    out.progress = s.progress();
    out.elapsedSeconds = s.startedMs ? double(end - *s.startedMs) / 1000.0 : 0.0;
    out.createdAt = b.createdMs;
    out.cancelledAt = b.cancelledMs;
    out.links = api::BatchLinks::of(b.id);
    if (withJobs) {
        out.jobs.emplace();
        for (const auto& j : ctx.jobs.batchJobs(b.id)) out.jobs->push_back(j.id);
    }
    return out;
}

void createBatch(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const api::BatchCreate body = readCreateBody<api::BatchCreate>(req);
    const Admission admission = admit(ctx, req, body);
    NewBatch batch = admission.record<NewBatch>(body);
    batch.settings = body.settings;
    const std::vector<nlohmann::json> overrides = frameOverrides(ctx, body.frames, admission.scene);
    batch.frames.reserve(overrides.size());
    for (const auto& o : overrides) {
        nlohmann::json frame = body.settings;
        frame.update(o);
        const RenderSettings s = readSettings(frame);
        if (batch.frames.empty()) {  // the limits are on what every frame shares
            checkLimits(ctx.config, s);
            checkDeviceMemory(ctx.config, admission.scene, s);
        }
        batch.frames.emplace_back(s.toJson(), s.passes);
    }
    const auto [record, created] = createWithinLimits(res, admission, [&] { return ctx.jobs.createBatch(batch); });
    sendCreated(ctx, res, created, api::paths::batch(record.id), batchView(ctx, record, true).toJson());
}

BatchRecord findBatch(Context& ctx, const httplib::Request& req) {
    const std::string id = pathId(req, 1, isBatchId, "batch");
    auto b = ctx.jobs.batch(id);
    // Another client's batch is answered exactly like a missing one: existence does not leak.
    if (!b || !ctx.caller(req).owns(b->owner)) throw ApiError(404, ErrorCode::kNotFound, "no such batch", {{"id", id}});
    return *b;
}

void listBatches(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const int limit = queryInt(req, "limit", 20, 1, 100);
    const int offset = queryInt(req, "offset", 0, 0, 1 << 30);
    const Caller caller = ctx.caller(req);
    std::vector<BatchRecord> batches = ctx.jobs.listBatches(limit + 1, offset, caller.admin ? "" : caller.client);
    nlohmann::json out = {{"batches", nlohmann::json::array()}, {"nextOffset", nullptr}};
    for (size_t i = 0; i < batches.size() && int(i) < limit; ++i)
        out["batches"].push_back(batchView(ctx, batches[i], false).toJson());
    if (int(batches.size()) > limit) out["nextOffset"] = offset + limit;
    sendJson(res, 200, out);
}

// Like a job's stream: stored events after Last-Event-ID, then new ones, until every
// frame is finished and everything has been sent.
void streamBatchEvents(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const std::string id = findBatch(ctx, req).id;
    streamStoredEvents(ctx, res, id, lastEventId(req), [&ctx, id] {
        if (!ctx.jobs.batch(id)) return true;
        const BatchState state = ctx.jobs.summary(id).state;
        return state != BatchState::kQueued && state != BatchState::kRunning;
    });
}

std::string frameFileName(int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05d.exr", frame);
    return name;
}

void results(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const BatchRecord b = findBatch(ctx, req);
    api::BatchResults out;
    out.batch = b.id;
    out.state = ctx.jobs.summary(b.id).state;
    out.zip = api::BatchLinks::of(b.id).zip;
    for (const auto& j : ctx.jobs.batchJobs(b.id)) {
        api::BatchResultFrame f;
        f.frame = j.frame.value_or(0);
        f.job = j.id;
        f.state = j.state;
        f.name = frameFileName(f.frame);
        if (j.hasResult) {
            f.resultExr = api::paths::jobResultExr(j.id);
            f.resultPng = api::paths::job(j.id) + "/result.png";
        }
        out.frames.push_back(f);
    }
    sendJson(res, 200, out.toJson());
}

// Every finished frame's EXR as frame-NNNNN.exr, streamed: one file read per chunk.
void resultsZip(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    const BatchRecord b = findBatch(ctx, req);
    struct Frame {
        std::filesystem::path path;
        std::string name;
    };
    auto frames = std::make_shared<std::vector<Frame>>();
    uint64_t total = 0;
    size_t names = 0;
    for (const auto& j : ctx.jobs.batchJobs(b.id)) {
        if (j.state != JobState::kDone || !j.hasResult) continue;
        Frame f{ctx.files.jobFile(j.id, FileStore::kResultExr), frameFileName(j.frame.value_or(0))};
        std::error_code ec;
        const auto size = std::filesystem::file_size(f.path, ec);
        if (ec) continue;
        total += size;
        names += f.name.size();
        frames->push_back(f);
    }
    if (!StoredZip::fits(frames->size(), total, names))
        throw ApiError(422, ErrorCode::kTooLarge,
                       "the results exceed what one zip (no zip64) holds; use the results listing",
                       {{"bytes", total}, {"frames", frames->size()}});
    res.set_header("Content-Disposition", "attachment; filename=\"" + b.id + ".zip\"");
    auto next = std::make_shared<size_t>(0);
    auto sinkPtr = std::make_shared<httplib::DataSink*>(nullptr);
    auto zip = std::make_shared<StoredZip>(
        [sinkPtr](std::string_view bytes) { return (*sinkPtr)->write(bytes.data(), bytes.size()); },
        ctx.clock.nowMs() / 1000);
    res.set_chunked_content_provider(
        "application/zip", [&ctx, frames, next, sinkPtr, zip](size_t, httplib::DataSink& sink) {
            *sinkPtr = &sink;
            if (*next < frames->size()) {
                const Frame& f = (*frames)[(*next)++];
                // A frame deleted since the listing is skipped; the archive stays valid.
                if (auto bytes = ctx.files.read(f.path))
                    if (!zip->add(f.name, *bytes)) return false;
                return true;
            }
            if (!zip->finish()) return false;
            sink.done();
            return true;
        });
}

}  // namespace

void registerBatchRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("POST", "/api/v1/batches", Scope::kClient,
               [&ctx](const auto& req, auto& res) { createBatch(ctx, req, res); });
    router.add("GET", "/api/v1/batches", Scope::kClient,
               [&ctx](const auto& req, auto& res) { listBatches(ctx, req, res); });
    router.add("GET", "/api/v1/batches/{id}", Scope::kClient, [&ctx](const auto& req, auto& res) {
        sendJson(res, 200, batchView(ctx, findBatch(ctx, req), true).toJson());
    });
    router.add("GET", "/api/v1/batches/{id}/events", Scope::kClient,
               [&ctx](const auto& req, auto& res) { streamBatchEvents(ctx, req, res); });
    router.add("POST", "/api/v1/batches/{id}/cancel", Scope::kClient, [&ctx](const auto& req, auto& res) {
        const BatchRecord b = findBatch(ctx, req);
        const BatchState summaryState = ctx.jobs.summary(b.id).state;
        const std::string state(api::toString(summaryState));
        if (summaryState != BatchState::kQueued && summaryState != BatchState::kRunning)
            throw ApiError(409, ErrorCode::kConflict, "the batch is already " + state, {{"state", state}});
        ctx.jobs.cancelBatch(b.id);
        sendJson(res, 200, batchView(ctx, *ctx.jobs.batch(b.id), true).toJson());
    });
    router.add("DELETE", "/api/v1/batches/{id}", Scope::kClient, [&ctx](const auto& req, auto& res) {
        const BatchRecord b = findBatch(ctx, req);
        if (auto jobs = ctx.jobs.removeBatch(b.id))
            for (const auto& id : *jobs) ctx.files.removeJob(id);
        res.status = 204;
    });
    router.add("GET", "/api/v1/batches/{id}/results", Scope::kClient,
               [&ctx](const auto& req, auto& res) { results(ctx, req, res); });
    router.add("GET", "/api/v1/batches/{id}/results.zip", Scope::kClient,
               [&ctx](const auto& req, auto& res) { resultsZip(ctx, req, res); });
}

}  // namespace pf::server
