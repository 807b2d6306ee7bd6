// The eye-path queues shared by the render passes: rays of this bounce (IN), rays of
// the next (OUT, appended by shade), their hits, appended shadow rays, the queue
// counters with their indirect-dispatch arguments, and this pass's radiance per path.
#ifndef PF_LIB_WAVEFRONT_GLSL
#define PF_LIB_WAVEFRONT_GLSL

#include "shared/types.h"
#include "shared/photon_types.h"
#include "shared/bindings.h"

layout(std430, binding = BINDING_RAYS_IN) restrict buffer RaysIn { GpuRay raysIn[]; };
layout(std430, binding = BINDING_RAYS_OUT) restrict buffer RaysOut { GpuRay raysOut[]; };
layout(std430, binding = BINDING_HITS) restrict buffer Hits { GpuHit hits[]; };
layout(std430, binding = BINDING_SHADOW_RAYS) restrict buffer ShadowRays { GpuShadowRay shadowRays[]; };
layout(std430, binding = BINDING_QUEUE) restrict coherent buffer Queue { GpuQueue queue; };
// rgb: radiance this pass gathered in slot s. Slot p < wave is pixel p of the wave;
// final-gather ray j of pixel p adds into slot p + (j + 1) * wave.
layout(std430, binding = BINDING_PASS_RADIANCE) restrict buffer PassRadiance { vec4 passRadiance[]; };
layout(std430, binding = BINDING_STATS) restrict coherent buffer Stats { GpuStats stats; };
// Diffuse hits waiting for their photon-map estimates (GpuEstimateQuery).
layout(std430, binding = BINDING_ESTIMATE_QUERIES) restrict buffer EstimateQueries {
    GpuEstimateQuery estimateQueries[];
};

#endif
