#include "scene/gltf_loader.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>

#include "common/error.h"
#include "common/log.h"
#include "common/sha256.h"
#include "scene/file_access_policy.h"
#include "scene/gltf_animation.h"
#include "scene/glb_container.h"
#include "scene/gltf_context.h"
#include "scene/gltf_extensions.h"
#include "scene/gltf_images.h"
#include "scene/gltf_lights_cameras.h"
#include "scene/gltf_materials.h"
#include "scene/gltf_meshes.h"
#include "scene/gltf_nodes.h"
#include "scene/gltf_portals.h"
#include "scene/gltf_environment.h"
#include "scene/gltf_preflight.h"
#include "scene/gltf_values.h"
#include "scene/scene_origin.h"

namespace pf {
namespace {

std::vector<uint8_t> readMainFile(const std::filesystem::path& file, size_t maxBytes) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw SceneError("GltfLoader::loadScene(): '" + file.string() +
                         "' is not a readable file");
    const auto size = std::filesystem::file_size(file, ec);
    if (ec)
        throw SceneError("GltfLoader::loadScene(): cannot stat '" + file.string() + "'");
    if (size > maxBytes) {
        throw SceneError("GltfLoader::loadScene(): '" + file.string() + "' has " +
                         std::to_string(size) + " bytes, over the limit of " +
                         std::to_string(maxBytes) + " (LoadOptions::maxFileBytes)");
    }
    std::vector<uint8_t> bytes(size);
    std::ifstream in(file, std::ios::binary);
    if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
        throw SceneError("GltfLoader::loadScene(): cannot read '" + file.string() + "'");
    return bytes;
}

// tinygltf's messages are newline-separated lists.
std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty()) out.push_back(line);
    }
    return out;
}

tinygltf::Model parseModel(std::span<const uint8_t> bytes, const FileAccessPolicy& policy,
                           const LoadOptions& options,
                           std::vector<std::string>* warnings) {
    const bool binary = hasGlbMagic(bytes);
    std::span<const uint8_t> container = bytes, json = bytes;
    if (binary) {
        const GlbChunks chunks = parseGlbContainer(bytes);
        container = chunks.container;
        json = chunks.json;
    }
    if (container.size() > std::numeric_limits<unsigned int>::max())
        throw SceneError(
            "GltfLoader::parseModel(): files of 4 GiB or more are not supported");
    preflightGltfJson(json, policy);

    tinygltf::TinyGLTF gltf;
    policy.install(gltf);
    ImageDecoder decoder(options.maxTexturePixels);
    decoder.install(gltf);
    tinygltf::Model model;
    std::string err, warn;
    const std::string base = policy.baseDirForTinygltf();
    const bool ok =
        binary
            ? gltf.LoadBinaryFromMemory(&model, &err, &warn, container.data(),
                                        static_cast<unsigned int>(container.size()), base)
            : gltf.LoadASCIIFromString(&model, &err, &warn,
                                       reinterpret_cast<const char*>(json.data()),
                                       static_cast<unsigned int>(json.size()), base);
    if (!ok) {
        std::string message = err.empty() ? "unknown error" : err;
        while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
            message.pop_back();
        throw SceneError("GltfLoader::parseModel(): tinygltf refused the file: " +
                         message);
    }
    for (const std::string& line : lines(err + "\n" + warn))
        warnings->push_back("tinygltf: " + line);
    return model;
}

// Where the camera that will render stands, in the file's coordinates: the options'
// camera transform, else that camera (the first for -1), else none.
std::optional<glm::dvec3> viewpointPosition(const Viewpoint& viewpoint, const std::vector<glm::dvec3>& cameras) {
    if (viewpoint.worldFromCamera) {
        const auto& m = *viewpoint.worldFromCamera;
        return glm::dvec3(m[12], m[13], m[14]);
    }
    const int index = viewpoint.camera == -1 ? 0 : viewpoint.camera;
    if (index < 0 || size_t(index) >= cameras.size()) return std::nullopt;
    return cameras[size_t(index)];
}

// The flattened hierarchy into the Scene, re-centred (scene_origin.h): cameras first,
// as the one that renders decides the origin, then every mesh instance measured, then
// meshes and lights placed relative to the origin. Transforms stay double until then.
void placeNodes(gltf::Context& ctx) {
    const gltf::FlattenedNodes nodes = gltf::flattenNodes(ctx);
    if (nodes.sceneIndex >= 0) {
        const tinygltf::Value& extras = ctx.model.scenes[size_t(nodes.sceneIndex)].extras;
        ctx.scene.extrasJson = gltf::toJson(extras).dump();
    }
    std::vector<glm::dvec3> cameraPositions;  // per Scene::cameras entry, file coordinates
    for (const gltf::NodeInstance& instance : nodes.instances) {
        const size_t before = ctx.scene.cameras.size();
        gltf::appendNodeCamera(ctx, instance.node, instance.worldFromNode);
        if (ctx.scene.cameras.size() > before) cameraPositions.push_back(glm::dvec3(instance.worldFromNode[3]));
    }
    gltf::MeshFlattener meshes(ctx);
    GeometryMeasure measure;
    // A portal's mesh marks an opening (gltf_portals.h): it is not geometry.
    gltf::PortalReader portals(ctx);
    std::vector<std::optional<int>> portalOf(nodes.instances.size());
    for (size_t i = 0; i < nodes.instances.size(); ++i) {
        const gltf::NodeInstance& instance = nodes.instances[i];
        portalOf[i] = portals.nodePortal(ctx, instance.node);
        const int mesh = ctx.model.nodes[size_t(instance.node)].mesh;
        if (mesh >= 0 && !portalOf[i]) meshes.measureInstance(mesh, instance.worldFromNode, &measure);
    }
    Scene& scene = ctx.scene;
    scene.origin = chooseSceneOrigin(measure, viewpointPosition(ctx.options.viewpoint, cameraPositions));
    for (size_t i = 0; i < scene.cameras.size(); ++i)
        scene.cameras[i].worldFromCamera[3] = glm::vec4(glm::vec3(cameraPositions[i] - scene.origin), 1.0f);
    const glm::dmat4 worldFromFile = glm::translate(glm::dmat4(1.0), -scene.origin);
    std::vector<size_t> instancesOfMesh(ctx.model.meshes.size(), 0);
    for (size_t i = 0; i < nodes.instances.size(); ++i) {
        const gltf::NodeInstance& instance = nodes.instances[i];
        const tinygltf::Node& node = ctx.model.nodes[size_t(instance.node)];
        if (portalOf[i]) {
            portals.appendNode(ctx, instance.node, *portalOf[i], worldFromFile * instance.worldFromNode);
        } else if (node.mesh >= 0) {
            const size_t before = scene.triangleCount();
            meshes.appendInstance(node.mesh, instance.worldFromNode);
            scene.nodeIndex.resize(scene.triangleCount(), uint32_t(instance.node));
            if (++instancesOfMesh[size_t(node.mesh)] == 2) ++scene.instancing.meshesUnderSeveralNodes;
            if (instancesOfMesh[size_t(node.mesh)] > 1)
                scene.instancing.copiedTriangles += scene.triangleCount() - before;
        }
        gltf::appendNodeLight(ctx, instance.node, worldFromFile * instance.worldFromNode);
    }
    portals.resolveLights(ctx);
    if (const std::string far = farGeometryWarning(scene.bounds, measure.typicalEdge()); !far.empty())
        ctx.warn(far);
}

// Reads every animation (a broken one fails the load even at rest) and, when the
// options give a time, poses the nodes before they are flattened.
void poseScene(gltf::Context& ctx) {
    const std::vector<gltf::Animation> animations = gltf::readAnimations(ctx);
    for (const gltf::Animation& a : animations)
        ctx.scene.animations.push_back({a.name, a.start, a.end, a.channelCount});
    const ScenePose& pose = ctx.options.pose;
    const std::string count = std::to_string(animations.size()) +
                              (animations.size() == 1 ? " animation" : " animations");
    if (pose.animation < -1 || (pose.animation >= 0 && size_t(pose.animation) >= animations.size())) {
        throw SceneError("GltfLoader::poseScene(): animation " + std::to_string(pose.animation) +
                         " is out of range: the scene has " + count + " (-1 plays them all)");
    }
    if (!pose.time) {
        if (!animations.empty())
            ctx.warn(count + " not applied: no time given, the scene is rendered at rest");
        ctx.scene.pose = pose;
        return;
    }
    if (!std::isfinite(*pose.time) || *pose.time < 0.0)
        throw SceneError("GltfLoader::poseScene(): time " + std::to_string(*pose.time) + " must be finite and >= 0");
    if (animations.empty())
        ctx.warn("time " + std::to_string(*pose.time) + " s given, but the scene has no animations: rendered at rest");
    else
        ctx.nodePose = gltf::poseNodes(ctx, animations, pose.animation, *pose.time);
    ctx.scene.pose = pose;
}

bool hasLight(const Scene& scene) {
    for (const PunctualLight& light : scene.lights) {
        if (light.intensity.x > 0 || light.intensity.y > 0 || light.intensity.z > 0)
            return true;
    }
    if (scene.environment && scene.environment->strength > 0 && glm::length(scene.environment->color) > 0)
        return true;
    return scene.emissiveTriangleCount() > 0;
}

Scene convertModel(const tinygltf::Model& model, const LoadOptions& options, const FileAccessPolicy& policy,
                   std::vector<std::string> parseWarnings) {
    if (model.asset.version.rfind("2.", 0) != 0) {
        throw SceneError("GltfLoader::convertModel(): glTF version '" +
                         model.asset.version + "' is not supported (only 2.x)");
    }
    Scene scene;
    scene.warnings = std::move(parseWarnings);
    gltf::Context ctx{model, options, scene};
    gltf::warnAboutExtensions(ctx);
    gltf::convertMaterials(ctx);
    poseScene(ctx);
    placeNodes(ctx);
    gltf::readEnvironment(ctx, policy);
    gltf::warnAboutRepairs(ctx);
    if (scene.triangleCount() == 0) {
        throw SceneError("GltfLoader::convertModel(): scene has no triangles" +
                         std::string(ctx.trianglesBeforeDrops
                                         ? " left after dropping invalid ones"
                                         : ""));
    }
    if (!hasLight(scene)) ctx.warn("scene has no lights: the image will be black");
    return scene;
}

Scene load(std::span<const uint8_t> bytes, const std::filesystem::path& baseDir,
           const LoadOptions& options) {
    try {
        if (bytes.size() > options.maxFileBytes) {
            throw SceneError("GltfLoader::load(): " + std::to_string(bytes.size()) +
                             " bytes, over the limit of " +
                             std::to_string(options.maxFileBytes) +
                             " (LoadOptions::maxFileBytes)");
        }
        const FileAccessPolicy policy(baseDir, options.maxFileBytes);
        std::vector<std::string> warnings;
        const tinygltf::Model model = parseModel(bytes, policy, options, &warnings);
        Scene scene = convertModel(model, options, policy, std::move(warnings));
        scene.contentHash = sha256Hex(bytes);
        for (const std::string& w : scene.warnings) log::debug("GltfLoader: " + w);
        return scene;
    } catch (const SceneError&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw SceneError("GltfLoader::load(): out of memory while loading the scene");
    } catch (const std::exception& e) {
        // tinygltf and nlohmann may throw on input we did not foresee: still bad input.
        throw SceneError(std::string("GltfLoader::load(): ") + e.what());
    }
}

}  // namespace

Scene loadScene(const std::filesystem::path& file, const LoadOptions& options) {
    const std::vector<uint8_t> bytes = readMainFile(file, options.maxFileBytes);
    std::error_code ec;
    const std::filesystem::path folder =
        std::filesystem::absolute(file, ec).parent_path();
    Scene scene = load(bytes, folder, options);
    scene.sourcePath = file.string();
    log::info("GltfLoader: loaded " + file.string() + ": " +
              std::to_string(scene.triangleCount()) + " triangles, " +
              std::to_string(scene.warnings.size()) + " warnings");
    return scene;
}

Scene loadSceneFromMemory(std::span<const uint8_t> bytes,
                          const std::filesystem::path& baseDir,
                          const LoadOptions& options) {
    return load(bytes, baseDir, options);
}

}  // namespace pf
