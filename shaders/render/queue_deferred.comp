// One invocation after shade: the indirect-dispatch sizes of the work shade deferred
// (shadow rays and photon-map estimate queries) from the counts it appended, so the
// host never reads a count back.
//   in/out: QUEUE
#define WAVEFRONT_STATS
#include "lib/dispatch.glsl"
#include "lib/wavefront.glsl"

layout(local_size_x = 1) in;

void main() {
    queue.shadowDispatch = groupsFor(queue.shadowCount);
    queue.estimateDispatch = groupsFor(queue.estimateCount);
    atomicAdd(stats.shadowRaysTraced, queue.shadowCount);
    atomicAdd(stats.estimateQueries, queue.estimateCount);
}
