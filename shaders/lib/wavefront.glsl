// The eye-path queues shared by the render passes: rays of this bounce (IN), rays of
// the next (OUT, appended by shade), their hits, appended shadow rays, the queue
// counters with their indirect-dispatch arguments, this pass's radiance per slot, and
// the estimate queries. A shader declares only the groups it uses, by defining
// WAVEFRONT_RAYS, WAVEFRONT_SHADOW, WAVEFRONT_RADIANCE, WAVEFRONT_ESTIMATES or
// WAVEFRONT_STATS before including this file: compute shaders may bind only 16
// storage blocks on common drivers (llvmpipe, NVIDIA), and Mesa counts declared ones.
#ifndef PF_LIB_WAVEFRONT_GLSL
#define PF_LIB_WAVEFRONT_GLSL

#include "shared/types.h"
#include "shared/photon_types.h"
#include "shared/bindings.h"

layout(std430, binding = BINDING_QUEUE) restrict coherent buffer Queue { GpuQueue queue; };

#ifdef WAVEFRONT_RAYS
layout(std430, binding = BINDING_RAYS_IN) restrict buffer RaysIn { GpuRay raysIn[]; };
layout(std430, binding = BINDING_RAYS_OUT) restrict buffer RaysOut { GpuRay raysOut[]; };
layout(std430, binding = BINDING_HITS) restrict buffer Hits { GpuHit hits[]; };
#endif
#ifdef WAVEFRONT_SHADOW
layout(std430, binding = BINDING_SHADOW_RAYS) restrict buffer ShadowRays { GpuShadowRay shadowRays[]; };
#endif
#ifdef WAVEFRONT_RADIANCE
// rgb: radiance this pass gathered in slot s. Slot p < wave is pixel p of the wave;
// final-gather ray j of pixel p adds into slot p + (j + 1) * wave.
layout(std430, binding = BINDING_PASS_RADIANCE) restrict buffer PassRadiance { vec4 passRadiance[]; };
#endif
#ifdef WAVEFRONT_STATS
layout(std430, binding = BINDING_STATS) restrict coherent buffer Stats { GpuStats stats; };
#endif
#ifdef WAVEFRONT_ESTIMATES
// Diffuse hits waiting for their photon-map estimates (GpuEstimateQuery).
layout(std430, binding = BINDING_ESTIMATE_QUERIES) restrict buffer EstimateQueries {
    GpuEstimateQuery estimateQueries[];
};
#endif

#endif
