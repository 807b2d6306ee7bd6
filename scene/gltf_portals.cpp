#include "scene/gltf_portals.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "common/error.h"
#include "scene/gltf_accessors.h"
#include "scene/gltf_values.h"

namespace pf::gltf {
namespace {

[[noreturn]] void fail(const char* function, const std::string& why) {
    throw SceneError(std::string("GltfLoader::") + function + "(): " + kLightPortalsExtension + ": " + why);
}

std::string portalName(const std::vector<PortalDefinition>& portals, int index) {
    return named("portal", index, portals[size_t(index)].name);
}

PortalDefinition readDefinition(const tinygltf::Value& v, size_t index, size_t lightCount) {
    const std::string where = "portals[" + std::to_string(index) + "]";
    if (!v.IsObject()) fail("readPortalDefinitions", where + " is not an object");
    PortalDefinition d;
    if (v.Has("name")) {
        if (!v.Get("name").IsString()) fail("readPortalDefinitions", where + ".name is not a string");
        d.name = v.Get("name").Get<std::string>();
    }
    if (v.Has("lights")) {
        const tinygltf::Value& list = v.Get("lights");
        if (!list.IsArray()) fail("readPortalDefinitions", where + ".lights is not an array of light indices");
        d.gltfLights.emplace();
        for (size_t k = 0; k < list.ArrayLen(); ++k) {
            const tinygltf::Value& item = list.Get(int(k));
            const double n = item.IsNumber() ? item.GetNumberAsDouble() : -1.0;
            if (!(n >= 0.0) || std::floor(n) != n || n >= double(lightCount)) {
                fail("readPortalDefinitions", where + ".lights[" + std::to_string(k) +
                                                  "] is not a KHR_lights_punctual light index (the file has " +
                                                  std::to_string(lightCount) + " lights)");
            }
            d.gltfLights->push_back(int(n));
        }
    }
    for (const std::string& key : v.Keys())
        if (key != "name" && key != "lights" && key != "extras" && key != "extensions")
            fail("readPortalDefinitions", where + " has the unknown member '" + key + "'");
    return d;
}

glm::dvec3 transformPoint(const glm::dmat4& m, const glm::vec3& p) {
    return glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0));
}

}  // namespace

PortalReader::PortalReader(const Context& ctx) {
    const auto it = ctx.model.extensions.find(kLightPortalsExtension);
    if (it == ctx.model.extensions.end()) return;
    const tinygltf::Value& root = it->second;
    if (!root.IsObject() || !root.Has("portals") || !root.Get("portals").IsArray())
        fail("readPortalDefinitions", "the root extension needs a 'portals' array of at least one portal");
    const tinygltf::Value& list = root.Get("portals");
    for (size_t i = 0; i < list.ArrayLen(); ++i)
        m_portals.push_back(readDefinition(list.Get(int(i)), i, ctx.model.lights.size()));
}

std::optional<int> PortalReader::nodePortal(const Context& ctx, int nodeIndex) const {
    const std::vector<PortalDefinition>& portals = m_portals;
    const tinygltf::Node& node = ctx.model.nodes[size_t(nodeIndex)];
    const auto it = node.extensions.find(kLightPortalsExtension);
    if (it == node.extensions.end()) return std::nullopt;
    const std::string where = named("node", nodeIndex, node.name);
    const tinygltf::Value* ext = it->second.IsObject() ? &it->second : nullptr;
    const std::optional<int> portal = indexMember(ext, "portal");
    if (!portal || size_t(*portal) >= portals.size()) {
        fail("nodePortal", where + ": 'portal' is missing or not a portal index (the root extension lists " +
                               std::to_string(portals.size()) + " portals)");
    }
    if (node.mesh < 0)
        fail("nodePortal", where + " shows " + portalName(portals, *portal) + " but has no mesh (its quad)");
    return portal;
}

void PortalReader::appendNode(Context& ctx, int nodeIndex, int portal, const glm::dmat4& world) {
    std::vector<PortalDefinition>& portals = m_portals;
    const tinygltf::Node& node = ctx.model.nodes[size_t(nodeIndex)];
    const std::string where = named("node", nodeIndex, node.name) + " (" + portalName(portals, portal) + ")";
    if (size_t(node.mesh) >= ctx.model.meshes.size()) fail("appendNodePortal", where + ": mesh index out of range");
    const tinygltf::Mesh& mesh = ctx.model.meshes[size_t(node.mesh)];
    const std::string notQuad = where + ": its mesh must be one triangle primitive of two triangles whose corners "
                                        "form a planar parallelogram (a rectangle, or one sheared by the node's "
                                        "transform)";
    if (mesh.primitives.size() != 1 || mesh.primitives[0].mode != TINYGLTF_MODE_TRIANGLES)
        fail("appendNodePortal", notQuad);
    const tinygltf::Primitive& p = mesh.primitives[0];
    const auto position = p.attributes.find("POSITION");
    if (position == p.attributes.end()) fail("appendNodePortal", notQuad + "; it has no POSITION");
    const std::vector<glm::vec3> vertices = readVec3(ctx, position->second, "POSITION of " + where);
    std::vector<uint32_t> order;
    if (p.indices >= 0) order = readIndices(ctx, p.indices, "indices of " + where, vertices.size());
    else
        for (uint32_t i = 0; i < vertices.size(); ++i) order.push_back(i);
    if (order.size() != 6)
        fail("appendNodePortal", notQuad + "; it has " + std::to_string(order.size() / 3) + " triangles");
    // The corners in the render frame, in double; the two triangles' shared edge is the
    // diagonal, whose midpoint a parallelogram's other diagonal shares.
    std::array<glm::dvec3, 6> c;
    for (size_t i = 0; i < 6; ++i) c[i] = transformPoint(world, vertices[order[i]]);
    double size = 0;
    for (const glm::dvec3& q : c) size = std::max(size, glm::length(q - c[0]));
    const double tolerance = 1e-4 * size;
    auto same = [&](const glm::dvec3& a, const glm::dvec3& b) { return glm::length(a - b) <= tolerance; };
    std::vector<size_t> shared;  // corners of the first triangle that the second has
    for (size_t i = 0; i < 3; ++i)
        if (same(c[i], c[3]) || same(c[i], c[4]) || same(c[i], c[5])) shared.push_back(i);
    if (shared.size() != 2 || !(size > 0)) fail("appendNodePortal", notQuad);
    const glm::dvec3 a = c[shared[0]], b = c[shared[1]];
    const glm::dvec3 r = c[3 - shared[0] - shared[1]];  // the first triangle's own corner
    glm::dvec3 s{0.0};
    for (size_t i = 3; i < 6; ++i)
        if (!same(c[i], a) && !same(c[i], b)) s = c[i];
    const glm::dvec3 edgeU = a - r, edgeV = b - r;
    const double area = glm::length(glm::cross(edgeU, edgeV));
    if (!same(a + b, r + s) || !(area > 1e-6 * size * size) || !std::isfinite(area))
        fail("appendNodePortal", notQuad);
    LightPortal out;
    out.name = portals[size_t(portal)].name.empty() ? "portal " + std::to_string(portal) : portals[size_t(portal)].name;
    out.corner = glm::vec3(r);
    out.edgeU = glm::vec3(edgeU);
    out.edgeV = glm::vec3(edgeV);
    ++portals[size_t(portal)].nodes;
    m_shown.push_back(portal);
    ctx.scene.portals.push_back(out);
}

void PortalReader::resolveLights(Context& ctx) const {
    const std::vector<PortalDefinition>& portals = m_portals;
    Scene& scene = ctx.scene;
    for (size_t k = 0; k < scene.portals.size() && k < m_shown.size(); ++k) {
        LightPortal& portal = scene.portals[k];
        const PortalDefinition& d = portals[size_t(m_shown[k])];
        if (!d.gltfLights) continue;
        portal.lights.emplace();
        for (uint32_t i = 0; i < scene.lights.size(); ++i) {
            const PunctualLight& l = scene.lights[i];
            if (std::find(d.gltfLights->begin(), d.gltfLights->end(), l.gltfLight) != d.gltfLights->end() &&
                l.type == PunctualLight::Type::kDirectional)
                portal.lights->push_back(i);
        }
    }
    for (size_t p = 0; p < portals.size(); ++p) {
        const PortalDefinition& d = portals[p];
        const std::string who = std::string(kLightPortalsExtension) + ": " + portalName(portals, int(p));
        if (d.nodes == 0) ctx.warn(who + " is shown by no node: no light passes it");
        if (d.gltfLights)
            for (int light : *d.gltfLights)
                if (ctx.model.lights[size_t(light)].type != "directional")
                    ctx.warn(who + ": light " + std::to_string(light) + " is " + ctx.model.lights[size_t(light)].type +
                             ", and only directional lights shine through portals: it emits as without them");
    }
    const bool anyDirectional = std::any_of(scene.lights.begin(), scene.lights.end(), [](const PunctualLight& l) {
        return l.type == PunctualLight::Type::kDirectional;
    });
    if (!scene.portals.empty() && !anyDirectional)
        ctx.warn(std::string(kLightPortalsExtension) +
                 ": the scene has no directional light: its portals pass nothing");
}

}  // namespace pf::gltf
