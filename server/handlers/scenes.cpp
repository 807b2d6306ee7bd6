// Scenes (api/openapi.yaml: SceneUpload, Scene). A scene is uploaded once as the raw
// bytes of a .glb, or of a .gltf whose buffers and images are data: URIs; it is loaded
// by the engine's loader before it is stored, so nothing malformed or reaching outside
// the upload is ever queued, and it is stored by content hash (a repeat upload answers
// the existing scene).
#include <span>

#include "core/error.h"
#include "core/sha256.h"
#include "handlers/api_error.h"
#include "router.h"
#include "scene/gltf_loader.h"
#include "store/ids.h"

namespace pf::server {
namespace {

nlohmann::json sceneJson(const SceneRecord& s) {
    return {{"id", s.id},           {"format", s.format},       {"bytes", s.bytes},
            {"triangles", s.triangles}, {"materials", s.materials}, {"lights", s.lights},
            {"cameras", s.cameras}, {"warnings", s.warnings},   {"url", "/api/v1/scenes/" + s.id + "/file"}};
}

void uploadScene(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    if (req.body.empty()) throw ApiError(400, "empty_body", "the request body must be a .glb or .gltf file");
    if (req.body.size() > ctx.config.maxUploadBytes)
        throw ApiError(413, "too_large", "a scene may be at most " + std::to_string(ctx.config.maxUploadBytes) + " bytes");
    ctx.uploadBytes += req.body.size();
    const std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(req.body.data()), req.body.size());
    const std::string id = sha256Hex(bytes);
    if (auto existing = ctx.catalog.scene(id)) {
        sendJson(res, 200, sceneJson(*existing));
        return;
    }
    // An empty base directory: every external URI is refused, only data: URIs load.
    LoadOptions options;
    options.maxFileBytes = ctx.config.maxUploadBytes;
    Scene scene;
    try {
        scene = loadSceneFromMemory(bytes, {}, options);
    } catch (const SceneError& e) {
        throw ApiError(422, "invalid_scene", e.what());
    }
    SceneRecord record;
    record.id = id;
    record.format = req.body.compare(0, 4, "glTF") == 0 ? "glb" : "gltf";
    record.bytes = int64_t(req.body.size());
    record.triangles = int(scene.triangleCount());
    record.materials = int(scene.materials.size());
    record.lights = int(scene.lights.size() + (scene.emissiveTriangleCount() > 0 ? 1 : 0));
    record.cameras = int(scene.cameras.size());
    record.warnings = scene.warnings;
    ctx.files.writeAtomic(ctx.files.sceneFile(id, record.format), req.body);
    ctx.catalog.addScene(record);
    sendJson(res, 201, sceneJson(*ctx.catalog.scene(id)));
}

}  // namespace

void registerSceneRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("POST", "/api/v1/scenes", Scope::kClient,
               [&ctx](const auto& req, auto& res) { uploadScene(ctx, req, res); });
    router.add("GET", "/api/v1/scenes/{id}", Scope::kClient, [&ctx](const auto& req, auto& res) {
        const std::string id = pathId(req, 1, isSceneId, "scene");
        auto scene = ctx.catalog.scene(id);
        if (!scene) throw ApiError(404, "not_found", "no such scene");
        sendJson(res, 200, sceneJson(*scene));
    });
    router.add("GET", "/api/v1/scenes/{id}/file", Scope::kAny, [&ctx](const auto& req, auto& res) {
        const std::string id = pathId(req, 1, isSceneId, "scene");
        auto scene = ctx.catalog.scene(id);
        if (!scene) throw ApiError(404, "not_found", "no such scene");
        auto bytes = ctx.files.read(ctx.files.sceneFile(id, scene->format));
        if (!bytes) throw ApiError(500, "internal", "the scene file is missing from the data directory");
        res.set_content(*bytes, scene->format == "glb" ? "model/gltf-binary" : "model/gltf+json");
    });
}

}  // namespace pf::server
