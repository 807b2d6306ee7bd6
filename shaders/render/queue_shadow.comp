// One invocation: the indirect-dispatch size of the shadow pass from the number of
// shadow rays shade appended, so the host never reads a count back.
//   in/out: QUEUE
#include "lib/dispatch.glsl"
#include "lib/wavefront.glsl"

layout(local_size_x = 1) in;

void main() {
    queue.shadowDispatch = groupsFor(queue.shadowCount);
    atomicAdd(stats.shadowRaysTraced, queue.shadowCount);
}
