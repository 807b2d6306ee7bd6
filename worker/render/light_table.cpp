#include "render/light_table.h"

#include <cmath>

#include <glm/gtc/constants.hpp>

#include "shared/emission_guide.h"

namespace pf {
namespace {

// The portals that light `index` (directional, travelling along `direction`) shines
// through, appended to table.portals with their cdf by projected area; returns that
// area, 0 (and nothing appended) where it has none or they are all edge-on to it.
double appendPortals(const Scene& scene, uint32_t index, const glm::vec3& direction, LightTable& table) {
    const size_t first = table.portals.size();
    double total = 0;
    for (const LightPortal& p : scene.portals) {
        const double area = p.projectedArea(direction);
        if (!p.passes(index) || !(area > 0)) continue;
        gpu::GpuLightPortal g{};
        g.corner = glm::vec4(p.corner, 0.0f);
        g.edgeU = glm::vec4(p.edgeU, float(area));
        g.edgeV = glm::vec4(p.edgeV, 0.0f);
        table.portals.push_back(g);
        total += area;
    }
    double cdf = 0;
    for (size_t i = first; i < table.portals.size(); ++i) {
        cdf += table.portals[i].edgeU.w;
        table.portals[i].corner.w = i + 1 == table.portals.size() ? 1.0f : float(cdf / total);
    }
    return total;
}

}  // namespace

double emittedPower(const Material& material, float area) {
    const double sides = material.doubleSided ? 2.0 : 1.0;
    return sides * glm::pi<double>() * area * luminance(material.emission);
}

LightTable buildLightTable(const Scene& scene, const std::vector<uint32_t>& triangleOrder) {
    LightTable table;
    std::vector<double> power;
    const float radius = scene.bounds.empty() ? 1.0f : 0.5f * glm::length(scene.bounds.extent());

    for (uint32_t slot = 0; slot < triangleOrder.size(); ++slot) {
        const uint32_t t = triangleOrder[slot];
        const Material& m = scene.materials[scene.materialIndex[t]];
        if (!m.isEmissive()) continue;
        const glm::vec3* p = &scene.positions[3 * size_t(t)];
        const float area = 0.5f * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
        const double w = emittedPower(m, area);
        if (!(w > 0)) continue;
        gpu::GpuLight l{};
        l.radiance = glm::vec4(m.emission, 0.0f);
        l.meta = glm::uvec4(LIGHT_TRIANGLE, slot, m.doubleSided ? 1u : 0u, 0u);
        table.lights.push_back(l);
        table.source.push_back(scene.materialIndex[t]);
        power.push_back(w);
    }
    for (uint32_t index = 0; index < scene.lights.size(); ++index) {
        const PunctualLight& pl = scene.lights[index];
        gpu::GpuLight l{};
        l.position = glm::vec4(pl.position, 1.0f);
        l.direction = glm::vec4(glm::normalize(pl.direction), 0.0f);
        l.radiance = glm::vec4(pl.intensity, 0.0f);
        double w = luminance(pl.intensity);
        switch (pl.type) {
            case PunctualLight::Type::kPoint:
                l.meta.x = LIGHT_POINT;
                w *= 4.0 * glm::pi<double>();
                break;
            case PunctualLight::Type::kSpot: {
                l.meta.x = LIGHT_SPOT;
                l.params.z = std::cos(pl.outerConeAngle);
                l.params.w = std::cos(std::min(pl.innerConeAngle, pl.outerConeAngle));
                // Selection only needs a positive weight near the true power.
                const double half = 0.5 * (pl.innerConeAngle + pl.outerConeAngle);
                w *= 2.0 * glm::pi<double>() * (1.0 - std::cos(half));
                break;
            }
            case PunctualLight::Type::kDirectional: {
                l.meta.x = LIGHT_DIRECTIONAL;
                const uint32_t first = uint32_t(table.portals.size());
                const double through = w > 0 ? appendPortals(scene, index, glm::vec3(l.direction), table) : 0.0;
                if (through > 0) {  // power through its portals
                    l.meta.y = first;
                    l.meta.z = uint32_t(table.portals.size()) - first;
                    l.params.z = float(through);
                    w *= through;
                } else {
                    w *= glm::pi<double>() * radius * radius;  // power through the scene
                }
                break;
            }
        }
        if (!(w > 0)) continue;
        table.lights.push_back(l);
        table.source.push_back(index);
        power.push_back(w);
    }
    if (scene.environment) {
        const EnvironmentLight& env = *scene.environment;
        table.environmentMap = buildEnvironmentMap(env);
        gpu::GpuLight l{};
        l.direction = glm::vec4(std::cos(env.rotation), std::sin(env.rotation), 0.0f, 0.0f);
        l.radiance = glm::vec4(env.radiance(), 0.0f);
        l.meta = glm::uvec4(LIGHT_ENVIRONMENT, table.environmentMap.width, table.environmentMap.height, 0u);
        const double w = luminance(env.radiance()) * table.environmentMap.luminanceIntegral * glm::pi<double>() *
                         radius * radius;
        if (w > 0) {
            table.environment = int(table.lights.size());
            table.lights.push_back(l);
            table.source.push_back(0);
            power.push_back(w);
        }
    }
    // Guide ordinals: directional lights first, so that "the first n guided lights" is
    // the suns alone (emissionGuide auto) or every punctual light (all).
    for (const bool directional : {true, false})
        for (gpu::GpuLight& l : table.lights)
            if (l.meta.x != LIGHT_TRIANGLE && l.meta.x != LIGHT_ENVIRONMENT &&
                (l.meta.x == LIGHT_DIRECTIONAL) == directional &&
                table.guidedLights < EMISSION_GUIDE_MAX_LIGHTS) {
                l.meta.w = ++table.guidedLights;
                if (directional) ++table.directionalLights;
            }
    for (double w : power) table.totalPower += w;
    double cdf = 0;
    for (size_t i = 0; i < table.lights.size(); ++i) {
        cdf += power[i];
        table.lights[i].params.x = static_cast<float>(power[i] / table.totalPower);
        table.lights[i].params.y = static_cast<float>(cdf / table.totalPower);
    }
    if (!table.lights.empty()) table.lights.back().params.y = 1.0f;  // no gap at the top
    return table;
}

}  // namespace pf
