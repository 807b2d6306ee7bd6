// The radius a photon-map query gathers within: the estimator's radius, or less where
// a surface lies closer than that straight above the query point.
//   reads: the scene's BVH (lib/bvh_traverse.glsl; the alpha test too where the shader
//          defined it first)
// A density estimate averages the photons of a disc around the point. Where something
// covers the point at a height h below the radius — the ceiling above a light panel
// hung under it, the floor under a sofa, the inside of a slit — the disc reaches past
// the cover's edge into light that cannot reach the point, and the estimate leaks it
// in: the Cornell box's ceiling above its light read 10x the reference along the
// panel's edge, 39% of the image's relMSE at 64 passes (bench/README.md, "Gathers
// stop under covers"). A disc of radius h stays under the cover. The cost is one short
// closest-hit ray a query (render/shade.comp traces it once, as far as the widest such
// radius of the pass; each map's estimate takes the smaller of the two). Where nothing
// lies within the radius the estimate is unchanged, and once the progressive radius
// shrinks below h the cover stops mattering, so the estimate converges as before.
// Covers seen at a slant (a wall leaning over the point) count only where the normal
// meets them; a cover beside the normal is not looked for.
#ifndef PF_LIB_GATHER_RADIUS_GLSL
#define PF_LIB_GATHER_RADIUS_GLSL

#include "lib/bvh_traverse.glsl"
#include "lib/ray_offset.glsl"
#include "lib/gather_walls.glsl"
#include "lib/octahedral.glsl"
#include "lib/scene_buffers.glsl"

// p: the query point; ng: the unit geometric normal on the side the query looks from;
// offsetScale: rayOffsetScale of p's triangle (lib/ray_offset.glsl).
float gatherRadius(vec3 p, vec3 ng, float offsetScale, float radius) {
    if (!(radius > 0.0) || isinf(radius)) return radius;
    GpuHit h;
    return traceClosest(offsetRayOrigin(p, ng, offsetScale), ng, 0.0, radius, h) ? h.t : radius;
}

// One ray of findGatherWalls along unit w (in the tangent plane): the wall it meets, as
// vec4(m, d) of lib/gather_walls.glsl, or d = 0 where it meets none.
vec4 gatherWallAlong(vec3 p, vec3 origin, vec3 ng, vec3 w, float reach, float margin) {
    GpuHit h;
    if (!traceClosest(origin, w, 0.0, reach, h)) return vec4(0.0);
    GpuTriangle tri = triangleAt(h.triangle);
    vec3 c = cross(tri.v1.xyz - tri.v0.xyz, tri.v2.xyz - tri.v0.xyz);
    float len = length(c);
    if (!(len > 0.0)) return vec4(0.0);
    vec3 m = c / len;
    if (dot(m, w) < 0.0) m = -m;  // from the query toward the wall
    if (abs(dot(m, ng)) > GATHER_WALL_PARALLEL) return vec4(0.0);
    float d = dot(origin + h.t * w - p, m) - margin;
    return vec4(m, d > 0.0 ? d : 1e-30);  // d <= 0: the query touches the wall
}

// Keeps wall `f` (d > 0) among the `count` walls, unless one of them is the same plane.
void keepGatherWall(vec4 f, inout vec4 walls[GATHER_WALLS], inout uint count) {
    if (!(f.w > 0.0) || count >= uint(GATHER_WALLS)) return;
    for (uint i = 0u; i < count; ++i)
        if (dot(walls[i].xyz, f.xyz) > 0.9999 && abs(walls[i].w - f.w) <= 1e-4 * max(walls[i].w, f.w)) return;
    walls[count++] = f;
}

// The walls (lib/gather_walls.glsl) within `radius` of p along its tangent plane: the
// planes of the surfaces that rays along the plane meet there and that stand across it
// (a surface nearly parallel to it is the query's own curved surface or a cover, which
// gatherRadius handles). GATHER_WALLS rays at right angles, turned by `angle`, reach
// radius / cos(π / GATHER_WALLS): the one nearest a wall's normal meets any plane
// nearer than `radius`, unless another wall stands in its way — at an inner corner
// the nearer wall of the two. So two more rays run along each wall found that cuts the
// disc, both ways:
// in a corner of walls at right angles they meet the other wall square on (a small
// room, whose floor, ceiling and walls all lie within the radius of a query on a wall,
// needs them all: tests/gpu/render/hard_cases_test.cpp, LightOutsideAClosedRoom...).
// The rays run GATHER_WALL_LIFT x the radius (or the cover distance, where it is less)
// above the plane, so that a wall standing a hair above the floor (a ring set 1 mm over
// its plane, a wall modelled with a gap) is still met.
// Packed for GpuEstimateQuery: normals octahedral, distance 0 where there is no wall.
void findGatherWalls(vec3 p, vec3 ng, float offsetScale, float radius, float cover, float angle, out uvec4 normals,
                     out vec4 distances) {
    normals = uvec4(0u);
    distances = vec4(0.0);
    if (!(radius > 0.0) || isinf(radius)) return;
    vec3 origin = offsetRayOrigin(p, ng, offsetScale) + ng * (GATHER_WALL_LIFT * min(radius, cover));
    vec3 t, b;
    orthonormalBasis(ng, t, b);
    float reach = radius / cos(PI / float(GATHER_WALLS));
    float margin = GATHER_WALL_MARGIN * radius;
    vec4 walls[GATHER_WALLS];
    uint count = 0u;
    // One loop, so that the traversal is compiled once: rays 0 .. GATHER_WALLS - 1 turn
    // about the normal, then two run along each wall the first ones found.
    uint found = 0u;
    for (uint k = 0u; k < uint(3 * GATHER_WALLS); ++k) {
        vec3 w;
        if (k < uint(GATHER_WALLS)) {
            float phi = angle + float(k) * (2.0 * PI / float(GATHER_WALLS));
            w = cos(phi) * t + sin(phi) * b;
        } else {
            if (k == uint(GATHER_WALLS)) found = count;
            uint i = (k - uint(GATHER_WALLS)) / 2u;
            if (i >= found) break;
            vec3 along = cross(ng, walls[i].xyz);
            float len = length(along);  // |m's part in the plane|
            // Only a wall that cuts the disc (in-plane distance d / len under the radius)
            // can stand in the way of another that does.
            if (!(len > 1e-6) || !(walls[i].w < radius * len)) continue;
            w = ((k & 1u) == 0u ? along : -along) / len;
        }
        keepGatherWall(gatherWallAlong(p, origin, ng, w, reach, margin), walls, count);
    }
    for (uint i = 0u; i < count; ++i) {
        normals[i] = octahedralEncode(walls[i].xyz);
        distances[i] = walls[i].w;
    }
}

#endif
