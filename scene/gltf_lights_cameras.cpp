#include "scene/gltf_lights_cameras.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "common/format.h"
#include "scene/gltf_values.h"

namespace pf::gltf {
namespace {

bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void readSpotCone(Context& ctx, const tinygltf::Light& light, const std::string& who,
                  PunctualLight* out) {
    double inner = light.spot.innerConeAngle, outer = light.spot.outerConeAngle;
    const double halfPi = std::numbers::pi / 2;
    if (!std::isfinite(inner) || !std::isfinite(outer) || inner < 0 || outer > halfPi ||
        !(inner < outer)) {
        ctx.warn(who + ": spot cone angles (inner " + formatNumber(inner) + ", outer " +
                 formatNumber(outer) + ") outside 0 <= inner < outer <= pi/2, clamped");
        outer =
            std::isfinite(outer) ? std::clamp(outer, 1e-4, halfPi) : std::numbers::pi / 4;
        inner = std::isfinite(inner) ? std::clamp(inner, 0.0, outer * 0.999) : 0.0;
    }
    out->innerConeAngle = float(inner);
    out->outerConeAngle = float(outer);
}

}  // namespace

bool rigidPart(const glm::dmat4& m, glm::mat4* out) {
    const glm::dvec3 back(m[2]), up(m[1]), origin(m[3]);
    if (!finite(back) || !finite(up) || !finite(origin)) return false;
    const double backLength = glm::length(back);
    if (!(backLength > 1e-12)) return false;
    const glm::dvec3 z = back / backLength;
    glm::dvec3 y = up - glm::dot(up, z) * z;
    const double yLength = glm::length(y);
    if (!(yLength > 1e-12)) return false;
    y /= yLength;
    const glm::dvec3 x = glm::cross(y, z);
    *out = glm::mat4(glm::vec4(glm::vec3(x), 0), glm::vec4(glm::vec3(y), 0),
                     glm::vec4(glm::vec3(z), 0), glm::vec4(glm::vec3(origin), 1));
    return true;
}

void appendNodeLight(Context& ctx, int nodeIndex, const glm::dmat4& world) {
    const tinygltf::Node& node = ctx.model.nodes[size_t(nodeIndex)];
    const tinygltf::Value* ext = findExtension(node.extensions, "KHR_lights_punctual");
    if (!ext) return;
    const std::string where = named("node", nodeIndex, node.name);
    std::optional<int> index = indexMember(ext, "light");
    if (!index || size_t(*index) >= ctx.model.lights.size()) {
        throw SceneError(
            "GltfLoader::appendNodeLight(): " + where +
            ": KHR_lights_punctual light index missing or out of range (the file has " +
            std::to_string(ctx.model.lights.size()) + " lights)");
    }
    const tinygltf::Light& light = ctx.model.lights[size_t(*index)];
    const std::string who = named("light", *index, light.name);
    PunctualLight out;
    out.name = light.name.empty() ? "light " + std::to_string(*index) : light.name;
    if (light.type == "point") {
        out.type = PunctualLight::Type::kPoint;
    } else if (light.type == "spot") {
        out.type = PunctualLight::Type::kSpot;
        readSpotCone(ctx, light, who, &out);
    } else if (light.type == "directional") {
        out.type = PunctualLight::Type::kDirectional;
    } else {
        ctx.warn(who + ": unknown type '" + light.type + "', light skipped");
        return;
    }
    glm::dvec3 color(1.0);
    if (light.color.size() == 3) color = {light.color[0], light.color[1], light.color[2]};
    if (!finite(color) || glm::any(glm::lessThan(color, glm::dvec3(0.0))) ||
        !std::isfinite(light.intensity) || light.intensity < 0.0) {
        throw SceneError("GltfLoader::appendNodeLight(): " + who +
                         ": color and intensity must be finite and >= 0");
    }
    out.intensity = glm::vec3(color * light.intensity / double(kLumensPerWatt));
    if (light.range > 0.0)
        ctx.warn(who + ": range " + formatNumber(light.range) +
                 " ignored (inverse-square falloff)");

    const glm::dvec3 position(world * glm::dvec4(0, 0, 0, 1));
    const glm::dvec3 direction = glm::dmat3(world) * glm::dvec3(0, 0, -1);
    const double length = glm::length(direction);
    if (!finite(position) || !(length > 1e-12) || !std::isfinite(length)) {
        ctx.warn(who + ": " + where + " has a degenerate transform, light skipped");
        return;
    }
    out.position = glm::vec3(position);
    out.direction = glm::vec3(direction / length);
    out.gltfLight = *index;
    ctx.scene.lights.push_back(out);
}

void appendNodeCamera(Context& ctx, int nodeIndex, const glm::dmat4& world) {
    const tinygltf::Node& node = ctx.model.nodes[size_t(nodeIndex)];
    if (node.camera < 0) return;
    const std::string where = named("node", nodeIndex, node.name);
    if (size_t(node.camera) >= ctx.model.cameras.size()) {
        throw SceneError("GltfLoader::appendNodeCamera(): " + where + ": camera " +
                         std::to_string(node.camera) + " out of range (the file has " +
                         std::to_string(ctx.model.cameras.size()) + " cameras)");
    }
    const tinygltf::Camera& camera = ctx.model.cameras[size_t(node.camera)];
    const std::string who = named("camera", node.camera, camera.name);
    if (camera.type != "perspective") {
        ctx.warn(who + " is " + (camera.type.empty() ? "untyped" : camera.type) +
                 ": only perspective cameras are supported, skipped");
        return;
    }
    Camera out;
    out.name = !camera.name.empty() ? camera.name
               : !node.name.empty() ? node.name
                                    : "camera " + std::to_string(node.camera);
    const double yfov = camera.perspective.yfov;
    if (!std::isfinite(yfov) || yfov <= 0.0 || yfov >= std::numbers::pi) {
        ctx.warn(who + ": yfov " + formatNumber(yfov) + " outside (0, pi), camera skipped");
        return;
    }
    out.yfov = float(yfov);
    const double aspect = camera.perspective.aspectRatio;
    out.aspectRatio = std::isfinite(aspect) && aspect > 0.0 ? float(aspect) : 0.0f;
    if (!rigidPart(world, &out.worldFromCamera)) {
        ctx.warn(who + ": " + where + " has a degenerate transform, camera skipped");
        return;
    }
    ctx.scene.cameras.push_back(out);
}

}  // namespace pf::gltf
