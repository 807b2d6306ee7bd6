// Adds this pass's radiance of each path to the image sum. Even and odd passes go to
// separate sums (the host binds the one for this pass's parity), so that their
// difference estimates the error without a reference (DESIGN.md "Progress").
// A sample with NaN, Inf or negative radiance is dropped and counted, never summed.
//   in:  PASS_RADIANCE[path + layer * wave] for each slot layer, and with u_cameraSplat
//        the pixel's camera connections this pass (CAMERA_SPLAT, photons/camera_connect.comp)
//   out: ACCUMULATION[3 * pixel + c] (rgb float sums), STATS.nonFiniteSamples
#define WAVEFRONT_RADIANCE
#define WAVEFRONT_STATS
#include "lib/dispatch.glsl"
#include "lib/wavefront.glsl"
#include "lib/camera_connection.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_ACCUMULATION) restrict buffer Sum { float sum[]; };
layout(std430, binding = BINDING_CAMERA_SPLAT) readonly restrict buffer Splat { uint splat[]; };

uniform uint u_firstPixel;  // in the bound range: the wave's first pixel less its band's
uniform uint u_pathCount;
uniform uint u_slotLayers;  // 1 + final-gather rays: slots of one pixel, u_waveSize apart
uniform uint u_waveSize;
uniform uint u_cameraSplat;  // 1: add CAMERA_SPLAT (bound at the band's range, as the sum is)

// The 64-bit fixed-point sum of one channel (lib/camera_connection.glsl).
float splatChannel(uint word) {
    return float(splat[word + 1u]) * (4294967296.0 / CAMERA_SPLAT_SCALE) + float(splat[word]) * (1.0 / CAMERA_SPLAT_SCALE);
}

void main() {
    uint path = globalIndex();
    if (path >= u_pathCount) return;
    vec3 L = vec3(0.0);
    for (uint layer = 0u; layer < u_slotLayers; ++layer) L += passRadiance[path + layer * u_waveSize].rgb;
    if (u_cameraSplat != 0u) {
        uint word = (u_firstPixel + path) * CAMERA_SPLAT_WORDS;
        L += vec3(splatChannel(word), splatChannel(word + 2u), splatChannel(word + 4u));
    }
    bool finite = !any(isnan(L)) && !any(isinf(L)) && all(greaterThanEqual(L, vec3(0.0)));
    if (!finite) {
        atomicAdd(stats.nonFiniteSamples, 1u);
        return;
    }
    uint base = 3u * (u_firstPixel + path);
    sum[base] += L.r;
    sum[base + 1u] += L.g;
    sum[base + 2u] += L.b;
}
