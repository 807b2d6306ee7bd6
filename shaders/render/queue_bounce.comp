// One invocation between bounces: the rays shade appended become the next bounce's
// queue (the host swaps RAYS_IN and RAYS_OUT), counters reset, and the ray passes'
// indirect-dispatch size follows. Live rays are thereby compacted every bounce.
//   in/out: QUEUE
#define WAVEFRONT_STATS
#include "lib/dispatch.glsl"
#include "lib/wavefront.glsl"

layout(local_size_x = 1) in;

void main() {
    atomicAdd(stats.raysTraced, queue.rayCount);
    queue.rayCount = queue.nextRayCount;
    queue.nextRayCount = 0u;
    queue.shadowCount = 0u;
    queue.estimateCount = 0u;
    queue.rayDispatch = groupsFor(queue.rayCount);
    queue.shadowDispatch = uvec4(0u, 1u, 1u, 0u);
    queue.estimateDispatch = uvec4(0u, 1u, 1u, 0u);
}
