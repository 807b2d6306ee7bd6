// Scenes (api/openapi.yaml: SceneUpload, Scene, SceneList). A scene arrives as
//   - the raw bytes of a .glb (or of a .gltf whose buffers and images are data: URIs),
//   - multipart/form-data, one part named "file" per file, its filename the file's path
//     relative to the scene folder (the browser client sends a folder this way), or
//   - application/zip holding the .gltf and its files (one top folder is allowed).
// A file set must hold exactly one .gltf or .glb. It is unpacked into a private folder
// in the data directory, loaded by the engine's loader from there (its file-access
// policy refuses any URI reaching outside the folder, naming it), repacked into one
// self-contained .glb (uploads/glb_packer.h says why that is lossless), and the .glb is
// loaded once more before it is stored: workers always fetch one file per scene.
// Stored by the SHA-256 of the .glb; a file set is also remembered by the hash of its
// sorted path+sha256 list, so uploading the same folder again answers the same scene
// without loading it. Each client sees only the scenes it uploaded.
#include <algorithm>
#include <span>

#include "common/error.h"
#include "common/sha256.h"
#include "handlers/api_error.h"
#include "handlers/worker_scope.h"
#include "router.h"
#include "scene/file_access_policy.h"
#include "scene/gltf_loader.h"
#include "store/ids.h"
#include "uploads/glb_packer.h"
#include "uploads/upload_files.h"
#include "uploads/zip_reader.h"

namespace pf::server {
namespace {

nlohmann::json sceneJson(const SceneRecord& s) {
    return {{"id", s.id},           {"format", s.format},       {"bytes", s.bytes},
            {"triangles", s.triangles}, {"materials", s.materials}, {"lights", s.lights},
            {"cameras", s.cameras}, {"warnings", s.warnings},   {"url", "/api/v1/scenes/" + s.id + "/file"}};
}

std::span<const uint8_t> asBytes(std::string_view s) {
    return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

bool hasExtension(const std::string& path, std::string_view ext) {
    std::string lower = path;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    return lower.size() > ext.size() && lower.compare(lower.size() - ext.size(), ext.size(), ext) == 0;
}

LoadOptions loadOptions(const ServerConfig& config) {
    LoadOptions options;
    options.maxFileBytes = std::max(config.maxUploadBytes, config.maxUnpackedBytes);
    return options;
}

template <typename Load>
Scene loadChecked(Load&& load) {
    try {
        return load();
    } catch (const SceneError& e) {
        throw ApiError(422, ErrorCode::kInvalidScene, e.what());
    }
}

// Stores a self-contained scene (a .glb, or a .gltf with only data: URIs) unless a scene
// with its hash exists, and records the owner; the answer's status says which.
void storeScene(Context& ctx, const std::string& owner, const std::string& bytes, const std::string& uploadHash,
                httplib::Response& res) {
    const std::string id = sha256Hex(asBytes(bytes));
    if (!ctx.catalog.scene(id)) {
        // An empty base directory: every external URI is refused, only data: URIs load.
        const Scene scene =
            loadChecked([&] { return loadSceneFromMemory(asBytes(bytes), {}, loadOptions(ctx.config)); });
        SceneRecord record;
        record.id = id;
        record.format = bytes.compare(0, 4, "glTF") == 0 ? "glb" : "gltf";
        record.bytes = int64_t(bytes.size());
        record.triangles = int(scene.triangleCount());
        record.materials = int(scene.materials.size());
        record.lights = int(scene.lights.size() + (scene.emissiveTriangleCount() > 0 ? 1 : 0));
        record.cameras = int(scene.cameras.size());
        record.warnings = scene.warnings;
        ctx.files.writeAtomic(ctx.files.sceneFile(id, record.format), bytes);
        if (ctx.catalog.addScene(record)) res.status = 201;
    }
    ctx.catalog.addSceneOwner(id, owner);
    if (!uploadHash.empty()) ctx.catalog.addSceneUpload(uploadHash, id);
    sendJson(res, res.status == 201 ? 201 : 200, sceneJson(*ctx.catalog.scene(id)));
}

// Removes the unpack folder however the upload ends.
struct UnpackDir {
    std::filesystem::path path;
    ~UnpackDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

// A file set: one .gltf (packed into a .glb) or one .glb, and the files it uses.
void storeFileSet(Context& ctx, const std::string& owner, std::vector<UploadFile> files, httplib::Response& res) {
    std::vector<const UploadFile*> mains;
    for (const auto& f : files)
        if (hasExtension(f.path, ".gltf") || hasExtension(f.path, ".glb")) mains.push_back(&f);
    if (mains.size() != 1) {
        nlohmann::json found = nlohmann::json::array();
        for (const auto* m : mains) found.push_back(m->path);
        throw ApiError(422, mains.empty() ? ErrorCode::kNoSceneFile : ErrorCode::kSeveralSceneFiles,
                       "an upload of several files must hold exactly one .gltf or .glb; it holds " +
                           std::to_string(mains.size()),
                       {{"found", found}});
    }
    const UploadFile& main = *mains[0];
    if (hasExtension(main.path, ".glb")) {  // self-contained: the other files are not needed
        storeScene(ctx, owner, main.bytes, "", res);
        return;
    }
    const std::string uploadHash = canonicalUploadHash(files);
    if (auto known = ctx.catalog.sceneOfUpload(uploadHash)) {
        ctx.catalog.addSceneOwner(*known, owner);
        sendJson(res, 200, sceneJson(*ctx.catalog.scene(*known)));
        return;
    }
    // Paths passed checkUploadPath: relative, no "." or ".." segment, so each lands
    // inside the folder.
    UnpackDir dir{ctx.files.newUnpackDir()};
    for (const auto& f : files) ctx.files.writeAtomic(dir.path / f.path, f.bytes);
    const std::filesystem::path mainFile = dir.path / main.path;
    const LoadOptions options = loadOptions(ctx.config);
    const Scene unpacked = loadChecked([&] { return loadScene(mainFile, options); });
    const FileAccessPolicy policy(mainFile.parent_path(), options.maxFileBytes);
    const std::string glb = packGlb(main.bytes, [&](const std::string& uri) -> std::optional<std::string> {
        std::filesystem::path path;
        try {
            path = policy.resolveUri(uri);
        } catch (const SceneError&) {
            return std::nullopt;
        }
        return ctx.files.read(path);
    });
    const Scene packed = loadChecked([&] { return loadSceneFromMemory(asBytes(glb), {}, options); });
    if (packed.triangleCount() != unpacked.triangleCount() || packed.materials.size() != unpacked.materials.size())
        throw ApiError(500, ErrorCode::kInternal, "repacking the .gltf into a .glb changed the scene");
    storeScene(ctx, owner, glb, uploadHash, res);
}

void uploadScene(Context& ctx, const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > ctx.config.maxUploadBytes)
        throw ApiError(413, ErrorCode::kTooLarge,
                       "a scene may be at most " + std::to_string(ctx.config.maxUploadBytes) + " bytes");
    ctx.uploadBytes += req.body.size();
    const std::string owner = ctx.caller(req).client;
    UnpackLimits limits{ctx.config.maxUnpackedBytes, ctx.config.maxUploadEntries, ctx.config.maxCompressionRatio};
    const std::string type = req.get_header_value("Content-Type");
    if (req.is_multipart_form_data()) {
        std::vector<UploadFile> files;
        for (const auto& [name, part] : req.files) {
            if (name != "file")
                throw ApiError(400, ErrorCode::kUnknownField,
                               "multipart part '" + name.substr(0, 80) + "' is not 'file'",
                               {{"part", name.substr(0, 80)}});
            addUploadFile(files, part.filename, part.content, limits);
        }
        if (files.empty()) throw ApiError(400, ErrorCode::kEmptyBody, "the multipart upload holds no 'file' part");
        storeFileSet(ctx, owner, std::move(files), res);
    } else if (type.rfind("application/zip", 0) == 0 || type.rfind("application/x-zip-compressed", 0) == 0) {
        storeFileSet(ctx, owner, readZip(req.body, limits), res);
    } else {
        if (req.body.empty())
            throw ApiError(400, ErrorCode::kEmptyBody, "the request body must be a .glb or .gltf file");
        storeScene(ctx, owner, req.body, "", res);
    }
}

SceneRecord findScene(Context& ctx, const httplib::Request& req, bool workersToo) {
    const std::string id = pathId(req, 1, isSceneId, "scene");
    auto scene = ctx.catalog.scene(id);
    const Caller caller = ctx.caller(req);
    // A worker sees a scene only while its group holds a lease on one of its jobs.
    const bool visible = (workersToo && workerMayFetchScene(ctx, caller, id)) || caller.admin ||
                         ctx.catalog.sceneOwnedBy(id, caller.client);
    if (!scene || !visible) throw ApiError(404, ErrorCode::kNotFound, "no such scene", {{"id", id}});
    return *scene;
}

}  // namespace

void registerSceneRoutes(Router& router) {
    Context& ctx = router.context();
    router.add("POST", "/api/v1/scenes", Scope::kClient,
               [&ctx](const auto& req, auto& res) { uploadScene(ctx, req, res); });
    router.add("GET", "/api/v1/scenes", Scope::kClient, [&ctx](const auto& req, auto& res) {
        const int limit = queryInt(req, "limit", 20, 1, 100);
        const int offset = queryInt(req, "offset", 0, 0, 1 << 30);
        const Caller caller = ctx.caller(req);
        const auto scenes = ctx.catalog.scenes(caller.admin ? "" : caller.client, limit + 1, offset);
        nlohmann::json out = {{"scenes", nlohmann::json::array()}, {"nextOffset", nullptr}};
        for (size_t i = 0; i < scenes.size() && int(i) < limit; ++i) out["scenes"].push_back(sceneJson(scenes[i]));
        if (int(scenes.size()) > limit) out["nextOffset"] = offset + limit;
        sendJson(res, 200, out);
    });
    router.add("GET", "/api/v1/scenes/{id}", Scope::kClient,
               [&ctx](const auto& req, auto& res) { sendJson(res, 200, sceneJson(findScene(ctx, req, false))); });
    router.add("GET", "/api/v1/scenes/{id}/file", Scope::kAny, [&ctx](const auto& req, auto& res) {
        const SceneRecord scene = findScene(ctx, req, true);
        auto bytes = ctx.files.read(ctx.files.sceneFile(scene.id, scene.format));
        if (!bytes) throw ApiError(500, ErrorCode::kInternal, "the scene file is missing from the data directory");
        res.set_content(*bytes, scene.format == "glb" ? "model/gltf-binary" : "model/gltf+json");
    });
}

}  // namespace pf::server
