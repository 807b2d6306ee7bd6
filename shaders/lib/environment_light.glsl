// The environment light (LIGHT_ENVIRONMENT; render/environment_map.h builds its tables):
// radiance from infinity, a constant colour or an equirectangular image, scaled by
// GpuLight.radiance.rgb and turned about +y by its rotation.
//  - The image's top row is straight up (+y), its middle column towards +x: a direction
//    w' (after the rotation) has u = 1/2 + atan(w'.z, w'.x) / 2 pi, v = acos(w'.y) / pi
//    (v from the top row), the texel seen is the one that (u, v) falls in, nearest.
//  - Sampling (Pharr, Jakob & Humphreys, PBR 3rd ed., §14.2.4): a piecewise-constant 2D
//    distribution over (u, v) whose cells weigh luminance x sin(theta at the row's
//    centre), a marginal cdf over the rows and a conditional one per row; the solid-angle
//    pdf is p(u, v) / (2 pi^2 sin theta). A constant environment is sampled uniformly
//    over the sphere (pdf 1 / 4 pi).
//   in: TEXUNIT_ENVIRONMENT (RGBA32F texels), TEXUNIT_ENVIRONMENT_CDF (R32F: the
//       marginal cdf, height + 1 values, then each row's, width + 1 values)
// The C++ twin (environmentUv, environmentPdf, sampleEnvironment in
// render/environment_map.h) is what the CPU-side tests check the tables with.
#ifndef PF_LIB_ENVIRONMENT_LIGHT_GLSL
#define PF_LIB_ENVIRONMENT_LIGHT_GLSL

#include "shared/types.h"
#include "shared/bindings.h"
#include "lib/sampling.glsl"

layout(binding = TEXUNIT_ENVIRONMENT) uniform samplerBuffer environmentTexels;
layout(binding = TEXUNIT_ENVIRONMENT_CDF) uniform samplerBuffer environmentCdf;

uint environmentWidth(GpuLight l) { return l.meta.y; }
uint environmentHeight(GpuLight l) { return l.meta.z; }

// The image's frame from the world's: R_y(rotation) w.
vec3 environmentToImage(GpuLight l, vec3 w) {
    float c = l.direction.x, s = l.direction.y;
    return vec3(c * w.x + s * w.z, w.y, -s * w.x + c * w.z);
}

vec3 environmentToWorld(GpuLight l, vec3 w) {
    float c = l.direction.x, s = l.direction.y;
    return vec3(c * w.x - s * w.z, w.y, s * w.x + c * w.z);
}

vec2 environmentUv(GpuLight l, vec3 w) {
    vec3 q = environmentToImage(l, w);
    float u = 0.5 + atan(q.z, q.x) * (0.5 * INV_PI);
    float v = acos(clamp(q.y, -1.0, 1.0)) * INV_PI;
    return vec2(u, v);
}

vec3 environmentDirection(GpuLight l, vec2 uv) {
    float phi = 2.0 * PI * (uv.x - 0.5), theta = PI * uv.y;
    float st = sin(theta);
    return environmentToWorld(l, vec3(st * cos(phi), cos(theta), st * sin(phi)));
}

ivec2 environmentTexel(GpuLight l, vec2 uv) {
    int w = int(environmentWidth(l)), h = int(environmentHeight(l));
    return ivec2(clamp(int(uv.x * float(w)), 0, w - 1), clamp(int(uv.y * float(h)), 0, h - 1));
}

// The radiance arriving from direction w (unit, pointing away from the scene).
vec3 environmentRadiance(GpuLight l, vec3 w) {
    if (environmentWidth(l) == 0u) return l.radiance.rgb;
    ivec2 t = environmentTexel(l, environmentUv(l, w));
    return l.radiance.rgb * texelFetch(environmentTexels, t.y * int(environmentWidth(l)) + t.x).rgb;
}

// The cdf's mass of cell k (values at offset + k and offset + k + 1).
float environmentCellMass(int offset, int k) {
    return texelFetch(environmentCdf, offset + k + 1).x - texelFetch(environmentCdf, offset + k).x;
}

// The solid-angle density with which sampleEnvironment draws w.
float environmentPdf(GpuLight l, vec3 w) {
    uint width = environmentWidth(l), height = environmentHeight(l);
    if (width == 0u) return 0.25 * INV_PI;
    vec2 uv = environmentUv(l, w);
    float sinTheta = sin(PI * uv.y);
    if (!(sinTheta > 0.0)) return 0.0;
    ivec2 t = environmentTexel(l, uv);
    int row = int(height) + 1 + t.y * (int(width) + 1);
    float pUv = environmentCellMass(0, t.y) * float(height) * environmentCellMass(row, t.x) * float(width);
    return pUv / (2.0 * PI * PI * sinTheta);
}

// The cell of cdf values [offset, offset + n] that u falls in, and where in it (0..1).
int environmentFindCell(int offset, int n, float u, out float within) {
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        int mid = (lo + hi) >> 1;
        if (u < texelFetch(environmentCdf, offset + mid + 1).x) hi = mid;
        else lo = mid + 1;
    }
    float a = texelFetch(environmentCdf, offset + lo).x, b = texelFetch(environmentCdf, offset + lo + 1).x;
    within = clamp(b > a ? (u - a) / (b - a) : 0.5, 0.0, 0.99999994);
    return lo;
}

// A direction drawn by the environment's distribution, with its solid-angle pdf (0:
// none could be drawn).
vec3 sampleEnvironment(GpuLight l, vec2 u, out float pdf) {
    uint width = environmentWidth(l), height = environmentHeight(l);
    if (width == 0u) {
        pdf = 0.25 * INV_PI;
        return sampleUniformSphere(u);
    }
    float dv, du;
    int j = environmentFindCell(0, int(height), u.y, dv);
    int row = int(height) + 1 + j * (int(width) + 1);
    int i = environmentFindCell(row, int(width), u.x, du);
    vec2 uv = vec2((float(i) + du) / float(width), (float(j) + dv) / float(height));
    float sinTheta = sin(PI * uv.y);
    float pUv = environmentCellMass(0, j) * float(height) * environmentCellMass(row, i) * float(width);
    pdf = sinTheta > 0.0 ? pUv / (2.0 * PI * PI * sinTheta) : 0.0;
    return environmentDirection(l, uv);
}

#endif
