// Walls beside a photon-map query: no light through thin walls, none round inner corners
// (issue 27, item 4).
// A density estimate averages the photons of a disc around the query. Where a wall
// stands across the disc — the zero-thickness wall of a room whose sunlit outside face
// meets the floor, the mirror ring's thin wall on the caustic's floor, a partition —
// the disc reaches past the wall into light the query cannot see, and the photons on
// the wall itself add its light to the floor's: the bright lines along a room's inner
// corners. The photon filters of lib/knn.glsl cannot tell: the wall's photons lie in
// front of the query's plane, and the floor beyond the wall lies in it.
// So shade traces GATHER_WALLS short rays along the query's tangent plane (lib/
// gather_radius.glsl's findGatherWalls), at a random rotation per pixel and pass, and
// keeps the plane of each surface they meet that stands across the tangent plane. The
// search then takes no photon at or beyond a wall's plane (photonBeforeWalls), and the
// estimate divides by the area of the disc's part before the walls instead of π r²
// (gatherWallsDiscFraction, exact: the disc clipped by half-planes that all hold its
// centre, integrated piece by piece in angle). The photons and the area are the same
// region's, so the estimate stays a density estimate — of the floor's own light — and
// inner corners lose the boundary bias of a disc that the corner cuts off.
// Four rays at right angles find every wall nearer than cos 45° of the ray length, and
// most up to it; the rotation changes every pass, so a wall one pass misses, another
// finds. Where no ray meets a wall the estimate is unchanged.
// Walls are vec4(m, d): m the unit normal of the wall's plane pointing from the query
// to the wall, d > 0 the distance from the query point to the plane (already less
// GATHER_WALL_MARGIN x the ray length: shared/bindings.h). d = 0 marks no wall.
#ifndef PF_LIB_GATHER_WALLS_GLSL
#define PF_LIB_GATHER_WALLS_GLSL

#include "shared/bindings.h"
#include "lib/octahedral.glsl"
#include "lib/sampling.glsl"

vec4 gatherWalls[GATHER_WALLS];
uint gatherWallCount = 0u;

// The walls of a query, as shade stored them (GpuEstimateQuery.wallNormals, wallDistances).
void loadGatherWalls(uvec4 normals, vec4 distances) {
    gatherWallCount = 0u;
    for (int i = 0; i < GATHER_WALLS; ++i)
        if (distances[i] > 0.0) gatherWalls[gatherWallCount++] = vec4(octahedralDecode(normals[i]), distances[i]);
}

// Photon p on the query's side of every wall (query point x).
bool photonBeforeWalls(vec3 p, vec3 x) {
    for (uint i = 0u; i < gatherWallCount; ++i)
        if (dot(p - x, gatherWalls[i].xyz) >= gatherWalls[i].w) return false;
    return true;
}

// The part of the disc of radius R about the query in the plane of its unit normal n
// that lies before every wall, as a fraction of π R² (1 where no wall cuts it; at
// least GATHER_WALL_LEAST_FRACTION). In the plane a wall is the line at distance
// e = d / |m_t| along the unit direction of m_t, m's part in the plane: a photon of the
// plane lies before the wall exactly when it lies before that line, so photons and area
// agree. The clipped region's boundary in direction φ is r(φ) = min(R, e_i / cos(φ − α_i))
// over the walls ahead; its area ½∮ r² dφ is integrated exactly between the angles where
// the binding piece changes (a line meets the circle, two lines meet).
float gatherWallsDiscFraction(vec3 n, float R) {
    if (gatherWallCount == 0u || !(R > 0.0) || isinf(R)) return 1.0;
    vec3 t, b;
    orthonormalBasis(n, t, b);
    float alpha[GATHER_WALLS], e[GATHER_WALLS];
    vec2 dir[GATHER_WALLS];
    uint cuts = 0u;
    for (uint i = 0u; i < gatherWallCount; ++i) {
        vec3 m = gatherWalls[i].xyz;
        vec2 mt = vec2(dot(m, t), dot(m, b));
        float len = length(mt);
        if (!(len > 1e-6)) continue;  // a wall parallel to the plane cuts none of it
        float ei = gatherWalls[i].w / len;
        if (ei >= R) continue;
        dir[cuts] = mt / len;
        alpha[cuts] = atan(mt.y, mt.x);
        e[cuts] = ei;
        ++cuts;
    }
    if (cuts == 0u) return 1.0;
    // Break angles: each line's two meetings with the circle, each pair's meeting point.
    const int MOST = 2 * GATHER_WALLS + GATHER_WALLS * (GATHER_WALLS - 1) / 2;
    float breaks[MOST];
    int count = 0;
    for (uint i = 0u; i < cuts; ++i) {
        float h = acos(clamp(e[i] / R, 0.0, 1.0));
        breaks[count++] = alpha[i] - h;
        breaks[count++] = alpha[i] + h;
        for (uint j = i + 1u; j < cuts; ++j) {
            float det = dir[i].x * dir[j].y - dir[i].y * dir[j].x;
            if (abs(det) < 1e-6) continue;
            vec2 y = vec2(e[i] * dir[j].y - e[j] * dir[i].y, dir[i].x * e[j] - dir[j].x * e[i]) / det;
            breaks[count++] = atan(y.y, y.x);
        }
    }
    for (int i = 0; i < count; ++i) breaks[i] = mod(breaks[i], 2.0 * PI);
    for (int i = 1; i < count; ++i) {  // insertion sort: at most 14 angles
        float v = breaks[i];
        int j = i - 1;
        while (j >= 0 && breaks[j] > v) {
            breaks[j + 1] = breaks[j];
            --j;
        }
        breaks[j + 1] = v;
    }
    float area2 = 0.0;  // twice the area
    for (int k = 0; k < count; ++k) {
        float lo = breaks[k], hi = k + 1 < count ? breaks[k + 1] : breaks[0] + 2.0 * PI;
        if (!(hi > lo)) continue;
        float mid = 0.5 * (lo + hi);
        vec2 u = vec2(cos(mid), sin(mid));
        float r = R;
        int binding = -1;
        for (uint i = 0u; i < cuts; ++i) {
            float c = dot(u, dir[i]);
            if (c > 0.0 && e[i] < r * c) {
                r = e[i] / c;
                binding = int(i);
            }
        }
        if (binding < 0) {
            area2 += R * R * (hi - lo);
        } else {
            float a = alpha[binding];
            area2 += e[binding] * e[binding] * (tan(hi - a) - tan(lo - a));
        }
    }
    return clamp(area2 / (2.0 * PI * R * R), GATHER_WALL_LEAST_FRACTION, 1.0);
}

#endif
