#include "scene/scene_summary.h"

#include "scene/material_lobes.h"

namespace pf {
namespace {

using nlohmann::json;

json vec(const glm::vec3& v) { return json::array({v.x, v.y, v.z}); }
json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

// The bounds users read: the file's, exact in double; a scene made in code has only
// the render frame's.
json describeBounds(const Scene& scene) {
    if (!scene.fileBounds.empty())
        return {{"min", vec(scene.fileBounds.min)}, {"max", vec(scene.fileBounds.max)}};
    if (scene.bounds.empty()) return nullptr;
    return {{"min", vec(scene.inFile(scene.bounds.min))}, {"max", vec(scene.inFile(scene.bounds.max))}};
}

json describeMaterials(const Scene& scene, json* kinds) {
    std::vector<size_t> triangles(scene.materials.size(), 0);
    for (uint32_t m : scene.materialIndex) {
        if (m < triangles.size()) ++triangles[m];
    }
    *kinds = {{"diffuse", json::array()},
              {"mirror", json::array()},
              {"glossy", json::array()},
              {"glassSolid", json::array()},
              {"glassThinWalled", json::array()},
              {"emissive", json::array()}};
    json list = json::array();
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        if (triangles[i] == 0) continue;
        const Material& m = scene.materials[i];
        json entry = {{"name", m.name},
                      {"kind", kindOf(lobesOf(m))},
                      {"triangles", triangles[i]},
                      {"baseColor", vec(m.baseColor)},
                      {"doubleSided", m.doubleSided},
                      {"metallic", m.metallic},
                      {"roughness", m.roughness},
                      {"specular", m.specular}};
        const std::string kind = kindOf(lobesOf(m));
        if (kind == "glass") {
            entry["glass"] = m.thinWalled ? kGlassThinText : kGlassSolidText;
            entry["ior"] = m.ior;
            entry["transmission"] = m.transmission;
            (*kinds)[m.thinWalled ? "glassThinWalled" : "glassSolid"].push_back(m.name);
        } else {
            (*kinds)[kind].push_back(m.name);
        }
        if (m.baseColorTexture >= 0 && size_t(m.baseColorTexture) < scene.textures.size())
            entry["baseColorTexture"] = scene.textures[size_t(m.baseColorTexture)].name;
        if (m.isEmissive()) {
            entry["emission"] = vec(m.emission);
            (*kinds)["emissive"].push_back(m.name);
        }
        list.push_back(entry);
    }
    return list;
}

json describeLights(const Scene& scene) {
    json lights = {
        {"point", 0}, {"spot", 0}, {"directional", 0}, {"list", json::array()}};
    for (const PunctualLight& l : scene.lights) {
        const char* type = l.type == PunctualLight::Type::kPoint  ? "point"
                           : l.type == PunctualLight::Type::kSpot ? "spot"
                                                                  : "directional";
        lights[type] = lights[type].get<int>() + 1;
        json entry = {
            {"name", l.name},
            {"type", type},
            {"position", vec(scene.inFile(l.position))},
            {"direction", vec(l.direction)},
            {"intensity", vec(l.intensity)},
            {"units", l.type == PunctualLight::Type::kDirectional ? "W/m^2" : "W/sr"}};
        if (l.type == PunctualLight::Type::kSpot) {
            entry["innerConeAngle"] = l.innerConeAngle;
            entry["outerConeAngle"] = l.outerConeAngle;
        }
        lights["list"].push_back(entry);
    }
    // PHOTONFARM_light_portals: each opening, and the lights (Scene::lights names) it passes.
    lights["portals"] = json::array();
    for (const LightPortal& p : scene.portals) {
        json names = json::array();
        for (uint32_t i = 0; i < scene.lights.size(); ++i)
            if (scene.lights[i].type == PunctualLight::Type::kDirectional && p.passes(i))
                names.push_back(scene.lights[i].name);
        lights["portals"].push_back({{"name", p.name},
                                     {"corner", vec(scene.inFile(p.corner))},
                                     {"edges", {vec(p.edgeU), vec(p.edgeV)}},
                                     {"area", p.area()},
                                     {"lights", names}});
    }
    // PHOTONFARM_lights_environment (or --environment): null without one.
    lights["environment"] = nullptr;
    if (const auto& e = scene.environment) {
        lights["environment"] = {{"color", vec(e->color)},
                                 {"strength", e->strength},
                                 {"rotationDegrees", e->rotation * 180.0 / 3.14159265358979},
                                 {"image", e->image},
                                 {"units", "W/m^2/sr"}};
        if (e->hasImage() && e->width > 0) lights["environment"]["size"] = {e->width, e->height};
    }
    return lights;
}

}  // namespace

json describeScene(const Scene& scene) {
    json summary;
    summary["source"] = scene.sourcePath;
    summary["contentHash"] = scene.contentHash;
    summary["triangles"] = scene.triangleCount();
    summary["emissiveTriangles"] = scene.emissiveTriangleCount();
    summary["instancing"] = {{"meshesUnderSeveralNodes", scene.instancing.meshesUnderSeveralNodes},
                             {"copiedTriangles", scene.instancing.copiedTriangles}};
    summary["bounds"] = describeBounds(scene);
    summary["renderOrigin"] = vec(scene.origin);
    json kinds;
    summary["materials"] = describeMaterials(scene, &kinds);
    summary["materialKinds"] = kinds;
    summary["lights"] = describeLights(scene);
    json cameras = json::array();
    for (const Camera& c : scene.cameras) {
        cameras.push_back({{"name", c.name},
                           {"yfov", c.yfov},
                           {"aspectRatio", c.aspectRatio},
                           {"position", vec(scene.inFile(glm::vec3(c.worldFromCamera[3])))}});
    }
    summary["cameras"] = cameras;
    json animations = json::array();
    for (const AnimationInfo& a : scene.animations)
        animations.push_back({{"name", a.name}, {"start", a.start}, {"duration", a.end}, {"channels", a.channels}});
    summary["animations"] = animations;
    summary["pose"] = {{"time", scene.pose.time ? json(*scene.pose.time) : json(nullptr)},
                       {"animation", scene.pose.animation}};
    json textures = json::array();
    for (const Texture& t : scene.textures)
        textures.push_back({{"name", t.name}, {"width", t.width}, {"height", t.height}});
    summary["textures"] = textures;
    summary["warnings"] = scene.warnings;
    return summary;
}

}  // namespace pf
