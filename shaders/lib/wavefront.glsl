// The eye-path queues shared by the render passes: rays of this bounce (IN), rays of
// the next (OUT, appended by shade), their hits, appended shadow rays, the queue
// counters with their indirect-dispatch arguments, and this pass's radiance per path.
#ifndef PF_LIB_WAVEFRONT_GLSL
#define PF_LIB_WAVEFRONT_GLSL

#include "shared/types.h"
#include "shared/bindings.h"

layout(std430, binding = BINDING_RAYS_IN) restrict buffer RaysIn { GpuRay raysIn[]; };
layout(std430, binding = BINDING_RAYS_OUT) restrict buffer RaysOut { GpuRay raysOut[]; };
layout(std430, binding = BINDING_HITS) restrict buffer Hits { GpuHit hits[]; };
layout(std430, binding = BINDING_SHADOW_RAYS) restrict buffer ShadowRays { GpuShadowRay shadowRays[]; };
layout(std430, binding = BINDING_QUEUE) restrict coherent buffer Queue { GpuQueue queue; };
// rgb: radiance this pass gathered for path i (one path per pixel of the wave).
layout(std430, binding = BINDING_PASS_RADIANCE) restrict buffer PassRadiance { vec4 passRadiance[]; };
layout(std430, binding = BINDING_STATS) restrict coherent buffer Stats { GpuStats stats; };

#endif
