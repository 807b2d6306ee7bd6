#include "render/render_plan.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/format.h"
#include "render/photon_budget.h"
#include "shared/emission_guide.h"

namespace pf {

Estimator mapEstimator(Estimator setting, bool causticMap, bool pointLit) {
    if (setting == Estimator::kAuto) return causticMap && pointLit ? Estimator::kSppm : Estimator::kProgressive;
    return setting;
}

uint32_t guidedLightCount(EmissionGuideMode setting, uint32_t punctual, uint32_t directional) {
    return setting == EmissionGuideMode::kAll    ? punctual
           : setting == EmissionGuideMode::kAuto ? directional
                                                 : 0u;
}

RenderPlan planRender(const SceneFeatures& f, const RenderSettings& s) {
    RenderPlan p;
    auto why = [&](const std::string& line) { p.reasons.push_back(line); };
    why(f.lights ? "direct light: shadow rays to sampled points on lights (the scene has lights)"
                 : "no direct light: the scene has no lights (the image is black but for emitters)");
    p.photons = s.photons != 0 && f.lights;
    if (!p.photons)
        why(s.photons == 0 ? "no photons: photons = 0 asked for direct light and specular paths only"
                           : "no photons: nothing emits them");
    else
        why("global photon map, built by '" + std::string(toString(s.photonMap)) + "', estimated by '" +
            std::string(toString(s.estimator)) + "'");
    if (p.photons) {
        p.estimator = s.estimator;
        const std::string alpha = std::to_string(s.alpha);
        if (s.estimator == Estimator::kAuto)
            why(std::string("estimator 'auto'") + (s.estimator == RenderSettings{}.estimator ? " (the default)" : "") +
                ": a point-lit scene's caustic map by SPPM (a radius per pixel seeded by the " + std::to_string(s.k) +
                "-th nearest photon, shrinking with alpha " + alpha +
                ": its caustics concentrate light where one scene-wide radius blurs them), every other map by PPPM "
                "(one radius shrinking with alpha " + alpha +
                ": as good on indirect light and area-lit caustics, and cheaper); the bench at 256x256 has 'sppm' "
                "halving PPPM's error on point-lit caustics and 2-5% behind it on the area-lit rooms "
                "(bench/README.md)");
        else if (s.estimator == Estimator::kSppm)
            why(std::string("estimator 'sppm'") + (s.estimator == RenderSettings{}.estimator ? " (the default)" : "") +
                ": stochastic progressive photon mapping, a radius per pixel and map seeded by the " +
                std::to_string(s.k) + "-th nearest photon and shrinking with alpha " + alpha +
                ", both maps");
        else if (s.estimator == Estimator::kProgressive)
            why("estimator 'progressive' (PPPM): one scene-wide radius, shrinking with alpha " + alpha +
                "; caustics stay wide until it shrinks below them ('sppm' adapts per pixel)");
        else if (s.estimator == Estimator::kKnn)
            why("estimator 'knn': the " + std::to_string(s.k) + " nearest photons each pass (biased, not consistent)");
        else
            why("estimator 'radius': a fixed radius each pass (biased, not consistent)");
    }
    const bool specular = f.mirror || f.glass;
    if (p.photons) {
        if (s.causticMap == CausticMapMode::kOn) p.causticMap = true;
        else if (s.causticMap == CausticMapMode::kAuto) p.causticMap = specular;
        why(p.causticMap ? (s.causticMap == CausticMapMode::kOn ? "caustic map: forced on by causticMap = on"
                                                 : "caustic map: the scene has mirrors or glass")
                         : (s.causticMap == CausticMapMode::kOff ? "no caustic map: causticMap = off"
                                                  : "no caustic map: no mirror or glass to focus light"));
        why(PhotonBudget(s, p.causticMap && specular).describe());  // aimed only at mirrors and glass
        if (!p.causticMap && specular)
            why("caustic photons go to the global map (no caustic map)" +
                std::string(s.finalGather > 0 ? "; with a final gather the eye hit does not read it, so "
                                                "caustics seen directly are missing"
                                              : ""));
        if (p.causticMap) p.causticEstimator = mapEstimator(s.estimator, true, f.pointLit);
        p.globalEstimator = mapEstimator(s.estimator, false, f.pointLit);
        if (s.estimator == Estimator::kAuto && p.causticMap)
            why(f.pointLit ? "caustic map by SPPM: point lights emit most of the power, so caustics are sharp"
                           : "caustic map by PPPM: area lights emit most of the power, and their extent blurs "
                             "caustics as much as one scene-wide radius does");
        p.emissionGuide = guidedLightCount(s.emissionGuide, f.guidedLights, f.directionalLights) > 0;
        why(p.emissionGuide
                ? std::string(s.emissionGuide == EmissionGuideMode::kAll
                                  ? "emission guides (emissionGuide = all): punctual and directional lights"
                                  : "emission guides: directional lights (suns)") +
                      " learn, pass by pass, which directions (a sun: which points of its emission disc or its "
                      "light portals) send photons where the camera reads the maps, and emit " +
                      std::to_string(int(std::lround(100 * (1 - EMISSION_GUIDE_UNIFORM)))) +
                      "% of their photons by what they learned (flux divided by the density, so the image is the "
                      "same, with less noise)"
            : s.emissionGuide == EmissionGuideMode::kOff
                ? "no emission guide: emissionGuide = off, every light emits uniformly"
                : "no emission guide: no directional light (point, spot and area lights emit uniformly; "
                  "emissionGuide = all guides point and spot lights too)");
        if (s.cameraConnections != CameraConnectionsMode::kOff && p.causticEstimator == Estimator::kSppm)
            p.cameraConnections = s.cameraConnections == CameraConnectionsMode::kOnly ? kCameraConnectionsOnly
                                                                                     : kCameraConnectionsWeighted;
        why(p.cameraConnections == kCameraConnectionsWeighted
                ? std::string("camera connections: caustic photons on diffuse surfaces are also connected to the "
                              "camera, as a light tracer does (sharp caustics), weighted against the caustic map's "
                              "merge at the eye's first hit by the balance heuristic; caustics seen in mirrors and "
                              "through glass come from the map")
            : p.cameraConnections == kCameraConnectionsOnly
                ? std::string("camera connections only (cameraConnections = only): caustics the camera sees directly "
                              "come from connecting caustic photons to it, those in mirrors and glass from the map")
            : s.cameraConnections == CameraConnectionsMode::kOff
                ? std::string("no camera connections: cameraConnections = off")
            : p.causticMap ? std::string("no camera connections: they weigh against SPPM's per-pixel radii, and the "
                                         "caustic map is estimated by " + std::string(toString(*p.causticEstimator)))
                           : std::string("no camera connections: no caustic map"));
        p.finalGather = uint32_t(s.finalGather);
        why(p.finalGather ? "final gather: " + std::to_string(p.finalGather) + " rays per eye hit read the global map"
                          : "no final gather: the global map is read at the eye hit");
    }
    // A diffuse hit ends an eye path (shade.comp); only a specular hit continues it.
    const uint32_t maxDepth = uint32_t(std::max(1, s.maxDepth));
    if (specular) {
        p.eyeDepth = maxDepth;
        why("eye paths up to " + std::to_string(maxDepth) + " bounces (maxDepth): mirrors or glass continue them");
    } else {
        // A glossy hit's emission ray (MIS) is one round more, as gather rays are.
        const bool secondRound = p.finalGather > 0 || (f.microfacet && f.lights);
        p.eyeDepth = std::min(maxDepth, secondRound ? 2u : 1u);
        why(p.eyeDepth == 1 ? "eye paths end at their first hit: no mirror or glass to continue them"
                            : p.finalGather > 0
                                ? "eye paths end after the final-gather rays' hits: no mirror or glass to continue them"
                                : "eye paths end after the BRDF-sampled emission rays of glossy hits: no mirror or "
                                  "glass to continue them");
    }
    why(f.mirror ? "mirror lobe compiled: the scene has metal" : "no mirror code: no metal in the scene");
    why(f.glass ? "glass lobe compiled: the scene has transmission" : "no glass code: no transmission in the scene");
    why(f.textures ? "texture fetch compiled: base colour, metallic-roughness or normal textures"
                   : "no texture code: no textures");
    why(f.normalMap ? "normal mapping compiled: shading normals from normal textures in each vertex's tangent frame"
                    : "no normal-map code: no normal textures");
    why(f.alphaMask ? "alpha test compiled: camera, shadow and photon rays pass through alphaMode MASK cut-outs and, "
                      "with probability 1 - alpha, BLEND surfaces (stochastic transparency)"
                    : "no alpha test: every surface is opaque");
    why(f.emissiveTexture ? "emissive textures compiled: lights are chosen by emissiveFactor, each sampled point and "
                            "photon carries its texel"
                          : "no emissive-texture code: emitters are uniform");
    if (f.textures)
        why(f.secondUvSet ? "second uv set compiled: a material's textures read two TEXCOORD sets, its corners "
                            "carry both"
                          : "one uv set: each material's textures read one TEXCOORD set");
    why(f.microfacet ? "microfacet code compiled: GGX metals or dielectric specular layers (glTF BRDF); glossy hits "
                       "take direct light by light and BRDF sampling with MIS and photon estimates that evaluate "
                       "the BRDF per photon; roughness below " +
                           std::to_string(Material::kSmoothRoughness).substr(0, 4) + " is followed as a mirror"
                     : "no microfacet code: no rough metal and no dielectric specular layer");
    why(f.volume ? "volume attenuation compiled: Beer-Lambert inside solid glass (KHR_materials_volume)"
                 : "no volume code: no attenuating glass");
    p.variant = f.defines();
    p.variant.emplace_back("HAS_PHOTONS", p.photons ? "1" : "0");
    p.variant.emplace_back("HAS_CAUSTIC_MAP", p.causticMap ? "1" : "0");
    p.variant.emplace_back("FINAL_GATHER", std::to_string(p.finalGather));
    p.variant.emplace_back("HAS_VIEW_OCCUPANCY", p.photons ? "1" : "0");
    p.variant.emplace_back("HAS_EMISSION_GUIDE", p.emissionGuide ? "1" : "0");
    return p;
}

namespace {

std::string number(double v) { return formatNumber(v, 4); }

std::string colour(const glm::vec3& c, const std::string& unit) {
    if (c.x == c.y && c.y == c.z) return number(c.x) + " " + unit;
    return "(" + number(c.x) + ", " + number(c.y) + ", " + number(c.z) + ") " + unit;
}

std::string percent(double share) {
    return share > 0 && share < 0.001 ? "<0.1%" : number(std::round(1000 * share) / 10) + "%";
}

const char* typeName(PunctualLight::Type t) {
    return t == PunctualLight::Type::kPoint ? "point" : t == PunctualLight::Type::kSpot ? "spot" : "directional";
}

// "its light portals 'window' (1 m^2, 0.5 m^2 across its direction), from upstream of the
// scene": what light_table.cpp gave the sun `index`; their names into `names`.
std::string portalsOf(const Scene& scene, uint32_t index, const PunctualLight& l, std::vector<std::string>* names) {
    double area = 0, projected = 0;
    std::string list;
    for (const LightPortal& p : scene.portals) {
        if (!p.passes(index) || !(p.projectedArea(l.direction) > 0)) continue;
        list += (list.empty() ? "'" : ", '") + p.name + "'";
        names->push_back(p.name);
        area += p.area();
        projected += p.projectedArea(l.direction);
    }
    return std::string(names->size() == 1 ? "its light portal " : "its light portals ") + list + " (" + number(area) +
           " m^2, " + number(projected) +
           " m^2 across its direction; photons start upstream of the scene and are traced through them" +
           (names->size() > 1 ? ", each portal by its projected area)" : ")");
}

// Why a sun of a scene with portals still emits over the disc.
std::string unusedPortals(const Scene& scene, uint32_t index) {
    for (const LightPortal& p : scene.portals)
        if (p.passes(index)) return " (its light portals are edge-on to it)";
    return " (no light portal lists it)";
}

}  // namespace

std::string LightEmission::line() const {
    std::string out = type + " '" + name + "' (" + strength;
    if (power > 0)
        out += ", " + number(power) + " W" +
               (type != "directional" ? "" : portals.empty() ? " through the scene" : " through its portals");
    if (photonShare > 0) out += ", " + percent(photonShare) + " of the photons";
    out += "): " + emission;
    if (!caustic.empty()) out += "; " + caustic;
    return out;
}

nlohmann::json LightEmission::toJson() const {
    return {{"type", type},         {"name", name},         {"strength", strength},
            {"power", power},       {"photonShare", photonShare}, {"guided", guided},
            {"emission", emission}, {"portals", portals}, {"causticPhotons", causticPhotons},
            {"caustic", caustic},   {"text", line()}};
}

std::vector<LightEmission> planLightEmission(const Scene& scene, const PackedScene& packed, const RenderPlan& plan,
                                             const RenderSettings& s) {
    const LightTable& table = packed.lights;
    // What PhotonMaps does with the plan: the guided ordinals, and caustic photons aimed
    // only with a caustic map, mirrors or glass and a caustic count above 0.
    const uint32_t guided =
        plan.emissionGuide ? guidedLightCount(s.emissionGuide, table.guidedLights, table.directionalLights) : 0u;
    const bool specular = !packed.specularBounds.empty();
    const bool aimed =
        plan.photons && plan.causticMap && specular && PhotonBudget(s, true).forPass(0).causticPhotons > 0;
    const std::string sphere =
        specular ? "the bounding sphere of the mirrors and glass (radius " +
                       number(0.5 * glm::length(packed.specularBounds.extent())) + ")"
                 : "";
    auto causticOf = [&](LightEmission& e, const std::string& aimedHow) {
        if (!plan.photons || !specular || !(e.power > 0)) e.causticPhotons = "none";
        else if (!plan.causticMap) {
            e.causticPhotons = "global";
            e.caustic = "its photons through mirrors and glass are stored in the global map (no caustic map)";
        } else if (aimed) {
            e.causticPhotons = "aimed";
            e.caustic =
                "caustic photons aimed at " + sphere + aimedHow + (e.guided ? ", by their own emission guide" : "");
        } else {
            e.causticPhotons = "regular";
            e.caustic = "caustic photons: those of its photons that reach a mirror or glass first (causticPhotons = 0)";
        }
    };
    std::vector<LightEmission> out;
    for (uint32_t i = 0; i < scene.lights.size(); ++i) {
        const PunctualLight& l = scene.lights[i];
        LightEmission e;
        e.type = typeName(l.type);
        e.name = l.name;
        e.strength = colour(l.intensity, l.type == PunctualLight::Type::kDirectional ? "W/m^2" : "W/sr");
        const gpu::GpuLight* entry = nullptr;
        for (size_t k = 0; k < table.lights.size() && k < table.source.size(); ++k)
            if (table.lights[k].meta.x != LIGHT_TRIANGLE && table.lights[k].meta.x != LIGHT_ENVIRONMENT &&
                table.source[k] == i)
                entry = &table.lights[k];
        if (!entry) {
            e.emission = "no photons: it emits no power";
            e.causticPhotons = "none";
            out.push_back(e);
            continue;
        }
        e.photonShare = plan.photons ? entry->params.x : 0.0f;
        e.power = double(entry->params.x) * table.totalPower;
        e.guided = plan.photons && entry->meta.w != 0 && entry->meta.w <= guided;
        std::string over;
        switch (l.type) {
            case PunctualLight::Type::kPoint: over = "the sphere of directions"; break;
            case PunctualLight::Type::kSpot:
                over = "its cone (outer half-angle " + number(glm::degrees(double(l.outerConeAngle))) +
                       " degrees; flux weighted by the falloff)";
                break;
            case PunctualLight::Type::kDirectional:
                over = entry->meta.z > 0 ? portalsOf(scene, i, l, &e.portals)
                                         : "its emission disc (radius " + number(packed.sceneScale) +
                                               ", the scene's, upstream of it)" +
                                               (scene.portals.empty() ? "" : unusedPortals(scene, i));
                break;
        }
        if (!plan.photons) e.emission = "no photons (photons = 0): it lights by shadow rays alone";
        else if (e.guided)
            e.emission = "emission guide over " + over + ", emissionGuide " +
                         std::string(toString(s.emissionGuide)) + ": " +
                         std::to_string(int(std::lround(100 * (1 - EMISSION_GUIDE_UNIFORM)))) +
                         "% of its photons where eye paths read the maps, learned pass by pass, the rest uniform";
        else
            e.emission = "uniform over " + over +
                         (s.emissionGuide == EmissionGuideMode::kOff ? " (emissionGuide off)"
                          : entry->meta.w == 0
                              ? " (past the first " + std::to_string(EMISSION_GUIDE_MAX_LIGHTS) + " guided lights)"
                          : s.emissionGuide == EmissionGuideMode::kAuto
                              ? " (emissionGuide auto guides suns only; 'all' guides it too)"
                              : "");
        causticOf(e, l.type == PunctualLight::Type::kDirectional ? " over a disc of that radius" : "");
        out.push_back(e);
    }
    // Area lights: the emissive triangles of each material together.
    std::map<uint32_t, std::pair<uint32_t, double>> materials;  // triangles, selection probability
    for (size_t k = 0; k < table.lights.size() && k < table.source.size(); ++k)
        if (table.lights[k].meta.x == LIGHT_TRIANGLE) {
            auto& [triangles, share] = materials[table.source[k]];
            ++triangles;
            share += table.lights[k].params.x;
        }
    for (const auto& [material, counted] : materials) {
        const Material& m = scene.materials[material];
        LightEmission e;
        e.type = "emissive";
        e.name = m.name;
        e.strength = "emission " + colour(m.emission, "W/m^2/sr") + ", " + std::to_string(counted.first) +
                     (counted.first == 1 ? " triangle" : " triangles") + (m.doubleSided ? ", two-sided" : "");
        e.photonShare = plan.photons ? counted.second : 0.0;
        e.power = counted.second * table.totalPower;
        e.emission = plan.photons ? "cosine-weighted from points uniform over its triangles' area (area lights emit "
                                    "unguided)"
                                  : "no photons (photons = 0): it lights by shadow rays alone";
        causticOf(e, " from each sampled point");
        out.push_back(e);
    }
    if (scene.environment) {
        const EnvironmentLight& env = *scene.environment;
        LightEmission e;
        e.type = "environment";
        e.name = env.hasImage() ? env.image : "constant";
        e.strength = (env.hasImage() ? std::to_string(env.width) + "x" + std::to_string(env.height) +
                                           " equirectangular image x " + colour(env.radiance(), "(colour x strength)")
                                     : "radiance " + colour(env.radiance(), "W/m^2/sr")) +
                     ", rotated " + number(glm::degrees(double(env.rotation))) + " degrees about +y";
        const bool emits = table.environment >= 0;
        e.photonShare = plan.photons && emits ? table.lights[table.environment].params.x : 0.0f;
        e.power = emits ? double(table.lights[table.environment].params.x) * table.totalPower : 0.0;
        const std::string by =
            env.hasImage() ? "directions by its image's luminance x sin(theta)" : "uniform directions";
        e.emission = !emits         ? "no photons: it emits no power"
                     : plan.photons ? by + ", each from a disc of the scene's bounding radius (" +
                                          number(packed.sceneScale) + ") across it (unguided)"
                                    : "no photons (photons = 0): it lights by shadow rays alone";
        causticOf(e, " from a disc of that radius across each sampled direction");
        out.push_back(e);
    }
    return out;
}

namespace {

// An estimator's name, "" for none.
std::string nameOr(const std::optional<Estimator>& e) { return e ? std::string(toString(*e)) : std::string(); }

}  // namespace

nlohmann::json RenderPlan::toJson() const {
    nlohmann::json defines = nlohmann::json::object();
    for (const auto& [name, value] : variant) defines[name] = value;
    return {{"photons", photons}, {"causticMap", causticMap}, {"finalGather", finalGather}, {"eyeDepth", eyeDepth},
            {"emissionGuide", emissionGuide},
            {"cameraConnections", cameraConnections == kCameraConnectionsWeighted ? "weighted"
                                  : cameraConnections == kCameraConnectionsOnly   ? "only"
                                                                                   : "off"},
            {"estimator", nameOr(estimator)}, {"causticEstimator", nameOr(causticEstimator)},
            {"globalEstimator", nameOr(globalEstimator)},
            {"variant", defines}, {"reasons", reasons}};
}

}  // namespace pf
