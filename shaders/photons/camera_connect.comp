// Connects each recorded caustic light vertex to the camera (the light tracer's
// estimator; lib/camera_connection.glsl has the maths and the weights): one visibility
// ray to the lens, and the vertex's value, weighted against the caustic map's merge at
// the pixel, added to that pixel's fixed-point sum. Runs at the start of every eye pass
// with that pass's camera, so a moved camera re-projects the same photons.
//   in:  LIGHT_VERTICES (photon_scatter.comp), SPPM_PIXELS (the caustic map's radius of
//        each pixel before this pass's update), FrameBlock, TRIANGLES, BVH_NODES
//   out: CAMERA_SPLAT[pixel] += weight * value * p_eye (integer atomics)
// u_weighting: 1 the balance heuristic against the merge; 0 the connection carries the
// whole caustic of what the camera sees directly (cameraConnections = only).
// Bands (render/image_bands.h): one dispatch a band, SPPM_PIXELS and CAMERA_SPLAT bound
// at the band's ranges; a vertex that projects outside [u_firstPixel, u_firstPixel +
// u_bandPixels) waits for its own band's dispatch. In a band's statistics the caustic
// map's first slot layer comes first, so a pixel's entry is its offset in the band.
#include "lib/dispatch.glsl"
#include "lib/camera_connection.glsl"
#include "shared/photon_types.h"
#ifndef HAS_ALPHA_MASK
#define HAS_ALPHA_MASK 1
#endif
#if HAS_ALPHA_MASK
#include "lib/alpha_mask.glsl"
#endif
#include "lib/bvh_traverse.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_LIGHT_VERTICES) readonly restrict buffer LightVertices {
    GpuLightVertexCount lightVertexCount;
    GpuLightVertex lightVertices[];
};
layout(std430, binding = BINDING_SPPM_PIXELS) readonly restrict buffer SppmPixels { GpuSppmPixel sppmPixels[]; };
layout(std430, binding = BINDING_CAMERA_SPLAT) restrict buffer Splat { uint splat[]; };

uniform uint u_count;       // at least the vertices kept: the caustic photons stored, at most the capacity
uniform uint u_weighting;   // 1: MIS with the caustic merge; 0: connections alone
uniform float u_radiusCap;  // the caustic estimate's cap on SPPM radii (0: none)
uniform uint u_firstPixel;  // the band's
uniform uint u_bandPixels;

// 64-bit fixed-point add of one channel: low word, its carry, then the high word.
void splatChannel(uint word, float value) {
    float x = min(value * CAMERA_SPLAT_SCALE, 1.0e13);  // rounded down: < 1e-6 a splat
    if (!(x >= 1.0)) return;
    uint hi = uint(x * (1.0 / 4294967296.0));
    uint lo = uint(x - float(hi) * 4294967296.0);
    uint old = atomicAdd(splat[word], lo);
    if (old + lo < old) hi += 1u;  // the low word wrapped
    if (hi > 0u) atomicAdd(splat[word + 1u], hi);
}

void main() {
    uint i = globalIndex();
    if (i >= min(lightVertexCount.count, u_count)) return;
    GpuLightVertex v = lightVertices[i];
    CameraView view = cameraView(v.position.xyz, v.normal.xyz);
    if (!view.visible || view.pixel < u_firstPixel || view.pixel - u_firstPixel >= u_bandPixels) return;
    uint inBand = view.pixel - u_firstPixel;
    float weight = 1.0;
    if (u_weighting != 0u) {
        float R = sppmPixels[inBand].tau.w;
        if (u_radiusCap > 0.0) R = min(R, u_radiusCap);
        R = min(R, sharedMergeRadius(view.density));  // as estimate.comp caps it
        weight = connectionWeight(R, view.density);
    }
    vec3 value = v.value.rgb * (view.density * weight);
    if (!all(lessThan(value, vec3(3.0e38)))) return;  // NaN or Inf: never summed
    if (!(max(value.r, max(value.g, value.b)) > 0.0)) return;
    // The lens is a point: the ray stops just short of it.
    if (traceAny(v.origin.xyz, view.toCamera, 0.0, distance(v.origin.xyz, frame.worldFromCamera[3].xyz) * (1.0 - 1e-5)))
        return;
    uint base = inBand * CAMERA_SPLAT_WORDS;
    splatChannel(base, value.r);
    splatChannel(base + 2u, value.g);
    splatChannel(base + 4u, value.b);
}
