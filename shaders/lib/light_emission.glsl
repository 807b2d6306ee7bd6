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
    if (type == LIGHT_DIRECTIONAL) {
        // A disk of the scene's bounding radius, upstream of the scene.
        vec3 d = l.direction.xyz, t, bt;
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
