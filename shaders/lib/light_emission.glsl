// Photon emission (Purcell et al. 2003, §2.1; Jensen 2001, §5.1): a light chosen in
// proportion to its power from the light table, a point and direction on it, and the
// photon's flux so that N photons carry the lights' total power on average.
#ifndef PF_LIB_LIGHT_EMISSION_GLSL
#define PF_LIB_LIGHT_EMISSION_GLSL

#include "lib/lights.glsl"
#include "lib/sampling.glsl"

struct EmittedPhoton {
    vec3 origin;
    vec3 direction;
    vec3 power;  // W carried by this photon
    bool valid;
};

// Light portals (PHOTONFARM_light_portals; render/light_table.h): GpuLightPortal records,
// each directional light's together (GpuLight.meta.y the first, meta.z the count).
layout(binding = TEXUNIT_LIGHT_PORTALS) uniform usamplerBuffer portalTexels;  // 3 a portal
GpuLightPortal portalAt(uint i) {
    int k = int(3u * i);
    GpuLightPortal p;
    p.corner = uintBitsToFloat(texelFetch(portalTexels, k + 0));
    p.edgeU = uintBitsToFloat(texelFetch(portalTexels, k + 1));
    p.edgeV = uintBitsToFloat(texelFetch(portalTexels, k + 2));
    return p;
}

// Whether the line q + t d (any t) crosses the portal's parallelogram.
bool lineCrossesPortal(vec3 q, vec3 d, GpuLightPortal p) {
    vec3 n = cross(p.edgeU.xyz, p.edgeV.xyz);
    float nn = dot(n, n), dn = dot(d, n);
    if (!(abs(dn) > 1e-12 * sqrt(nn))) return false;
    vec3 x = q + d * (dot(p.corner.xyz - q, n) / dn) - p.corner.xyz;
    float s = dot(cross(x, p.edgeV.xyz), n) / nn, t = dot(cross(p.edgeU.xyz, x), n) / nn;
    return s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0;
}

// A directional light's photon through its portals: u2.x picks a portal by projected
// area (the portals' cdf) and, rescaled within that portal's interval, places the point
// with u2.y, so the unit square maps onto the portals uniformly by projected area (what
// an emission guide warps, lib/emission_guide.glsl, is then a density over the
// openings). The photon starts from that point moved back along the light's direction
// onto the plane of the scene's emission disc, 2 R upstream of the centre, and is traced
// like any other, so what stands outside the opening still shadows it. Its flux is the
// irradiance times the portals' projected area (GpuLight.params.z) over the photons;
// a line that crosses several of the light's portals could have been drawn through
// each, so it carries that share divided by how many it crosses.
EmittedPhoton emitThroughPortals(GpuLight l, vec2 u2, float share, vec3 sceneCenter, float sceneRadius) {
    uint first = l.meta.y, count = l.meta.z, k = 0u;
    float lo = 0.0, hi = portalAt(first).corner.w;
    while (k + 1u < count && u2.x >= hi) {
        ++k;
        lo = hi;
        hi = portalAt(first + k).corner.w;
    }
    GpuLightPortal p = portalAt(first + k);
    float s = clamp((u2.x - lo) / max(hi - lo, 1e-30), 0.0, 1.0);
    vec3 d = l.direction.xyz;
    vec3 q = p.corner.xyz + s * p.edgeU.xyz + u2.y * p.edgeV.xyz;
    uint crossings = 1u;
    for (uint j = 0u; j < count; ++j)
        if (j != k && lineCrossesPortal(q, d, portalAt(first + j))) ++crossings;
    EmittedPhoton e;
    e.origin = q - d * (dot(q - sceneCenter, d) + 2.0 * sceneRadius);
    e.direction = d;
    e.power = l.radiance.rgb * (l.params.z * share / float(crossings));
    e.valid = true;
    return e;
}

// An environment's photon: a direction w toward the sky drawn by the environment's
// distribution (uDirection, lib/environment_light.glsl), and a point uniform on the disc
// of `radius` about `centre` perpendicular to it, moved `upstream` back toward the sky;
// the photon travels along -w. The light crossing that disc from w is L(w) pi radius^2
// per unit solid angle, so its flux is that over the direction's pdf, times its share.
// The disc covers the sphere (centre, radius): the scene's bounding sphere, or for aimed
// caustic photons that of the mirrors and glass.
EmittedPhoton emitFromEnvironment(GpuLight l, vec2 uDirection, vec2 uDisc, float share, vec3 centre, float radius,
                                  float upstream) {
    EmittedPhoton e;
    float pdf;
    vec3 w = sampleEnvironment(l, uDirection, pdf);
    e.valid = pdf > 0.0;
    if (!e.valid) return e;
    vec3 d = -w, t, bt;
    orthonormalBasis(d, t, bt);
    float r = radius * sqrt(uDisc.x), phi = 2.0 * PI * uDisc.y;
    e.origin = centre - d * upstream + r * (cos(phi) * t + sin(phi) * bt);
    e.direction = d;
    e.power = environmentRadiance(l, w) * (PI * radius * radius * share / pdf);
    return e;
}

// `l` is the light chosen by power (selectLight); u2, u3 place the photon. `photons` is
// the number emitted this pass; `sceneCenter` and `sceneRadius` bound the scene for
// directional lights.
EmittedPhoton emitPhoton(GpuLight l, vec2 u2, vec2 u3, float photons, vec3 sceneCenter, float sceneRadius) {
    EmittedPhoton e;
    e.valid = false;
    float pSelect = l.params.x;
    if (pSelect <= 0.0) return e;
    float share = 1.0 / (pSelect * photons);
    uint type = l.meta.x;
    if (type == LIGHT_TRIANGLE) {
        TrianglePoint tp = sampleTrianglePoint(l.meta.y, u2);
        vec3 q = tp.position, n = tp.normal;
        float area = tp.area;
        if (!(area > 0.0)) return e;
        float sides = 1.0;
        if (l.meta.z != 0u) {  // two-sided: pick a side, each carries half the power
            sides = 2.0;
            if (u3.x < 0.5) n = -n;
            u3.x = fract(u3.x * 2.0);
        }
        e.direction = sampleCosineHemisphere(n, u3);
        e.origin = offsetRayOrigin(q, n, tp.offsetScale);
        // Flux of a Lambertian emitter: pi * area * radiance per side.
        e.power = l.radiance.rgb * tp.emission * (PI * area * sides * share);
        e.valid = true;
        return e;
    }
    if (type == LIGHT_ENVIRONMENT)
        return emitFromEnvironment(l, u3, u2, share, sceneCenter, sceneRadius, 2.0 * sceneRadius);
    if (type == LIGHT_DIRECTIONAL) {
        vec3 d = l.direction.xyz;
        if (l.meta.z != 0u) return emitThroughPortals(l, u2, share, sceneCenter, sceneRadius);
        // A disk of the scene's bounding radius, upstream of the scene.
        vec3 t, bt;
        orthonormalBasis(d, t, bt);
        float r = sceneRadius * sqrt(u2.x), phi = 2.0 * PI * u2.y;
        e.origin = sceneCenter - d * (2.0 * sceneRadius) +
                   r * (cos(phi) * t + sin(phi) * bt);
        e.direction = d;
        e.power = l.radiance.rgb * (PI * sceneRadius * sceneRadius * share);
        e.valid = true;
        return e;
    }
    e.origin = l.position.xyz;
    if (type == LIGHT_SPOT) {
        float cosOuter = l.params.z;
        e.direction = sampleUniformCone(l.direction.xyz, cosOuter, u2);
        float solidAngle = 2.0 * PI * (1.0 - cosOuter);
        e.power = l.radiance.rgb * (spotAttenuation(l, e.direction) * solidAngle * share);
    } else {
        e.direction = sampleUniformSphere(u2);
        e.power = l.radiance.rgb * (4.0 * PI * share);
    }
    e.valid = true;
    return e;
}

// The cone of directions from p that holds the sphere (centre, radius): its axis and
// cos(half-angle); from inside the sphere it is every direction (cos = -1).
void coneToward(vec3 p, vec3 centre, float radius, out vec3 axis, out float cosMax) {
    vec3 to = centre - p;
    float dist = length(to);
    axis = dist > 0.0 ? to / dist : vec3(0.0, 0.0, 1.0);
    cosMax = dist > radius ? sqrt(max(0.0, 1.0 - (radius / dist) * (radius / dist))) : -1.0;
}

// Caustic photons, with the budget spent where caustics come from: the direction is
// uniform in the cone that the bounding sphere of the scene's mirrors and glass
// subtends from the emission point, and the flux carries the cone's solid angle
// (1 / pdf), so the caustic map is unbiased wherever the sphere holds every specular
// surface. Photons that reach a diffuse surface first are not caustic and are dropped
// by the scatter pass; the regular emission provides everything else.
EmittedPhoton emitTargetedPhoton(GpuLight l, vec2 u2, vec2 u3, float photons, vec3 target, float targetRadius,
                                 float sceneRadius) {
    EmittedPhoton e;
    e.valid = false;
    float pSelect = l.params.x;
    if (pSelect <= 0.0) return e;
    float share = 1.0 / (pSelect * photons);
    uint type = l.meta.x;
    if (type == LIGHT_ENVIRONMENT)
        return emitFromEnvironment(l, u3, u2, share, target, targetRadius, targetRadius + 2.0 * sceneRadius);
    if (type == LIGHT_DIRECTIONAL) {
        vec3 d = l.direction.xyz, t, bt;
        orthonormalBasis(d, t, bt);
        float r = targetRadius * sqrt(u2.x), phi = 2.0 * PI * u2.y;
        e.origin = target - d * (targetRadius + 2.0 * sceneRadius) + r * (cos(phi) * t + sin(phi) * bt);
        e.direction = d;
        e.power = l.radiance.rgb * (PI * targetRadius * targetRadius * share);
        e.valid = true;
        return e;
    }
    vec3 axis;
    float cosMax;
    if (type == LIGHT_TRIANGLE) {
        TrianglePoint tp = sampleTrianglePoint(l.meta.y, u2);
        if (!(tp.area > 0.0)) return e;
        vec3 n = tp.normal;
        float sides = 1.0;
        if (l.meta.z != 0u) {  // two-sided: pick a side, each carries half the power
            sides = 2.0;
            if (u3.x < 0.5) n = -n;
            u3.x = fract(u3.x * 2.0);
        }
        coneToward(tp.position, target, targetRadius, axis, cosMax);
        e.direction = sampleUniformCone(axis, cosMax, u3);
        float cosLight = dot(e.direction, n);
        if (cosLight <= 0.0) return e;  // behind the emitting face: no light goes there
        e.origin = offsetRayOrigin(tp.position, n, tp.offsetScale);
        float solidAngle = 2.0 * PI * (1.0 - cosMax);
        // Radiance * cos * area / (pdf of the direction), per side.
        e.power = l.radiance.rgb * tp.emission * (cosLight * tp.area * solidAngle * sides * share);
        e.valid = true;
        return e;
    }
    e.origin = l.position.xyz;
    coneToward(e.origin, target, targetRadius, axis, cosMax);
    e.direction = sampleUniformCone(axis, cosMax, u2);
    float solidAngle = 2.0 * PI * (1.0 - cosMax);
    float falloff = type == LIGHT_SPOT ? spotAttenuation(l, e.direction) : 1.0;
    e.power = l.radiance.rgb * (falloff * solidAngle * share);
    e.valid = falloff > 0.0;
    return e;
}

#endif
