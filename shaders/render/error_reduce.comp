// Step 2 of 2 of the error estimate: one work group sums the partial sums and
// divides by the number of terms (3 per pixel).
//   in:  RESOLVED[0 .. u_partialCount) (partial sums of error_estimate.comp)
//   out: DISPLAY[0] = floatBitsToUint(relMSE estimate)
#include "shared/bindings.h"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_RESOLVED) readonly buffer Partials { float partials[]; };
layout(std430, binding = BINDING_DISPLAY) writeonly buffer Result { uint result[]; };

uniform uint u_partialCount;
uniform uint u_pixelCount;

shared float s_sum[WORKGROUP_SIZE];

void main() {
    float sum = 0.0;
    for (uint i = gl_LocalInvocationIndex; i < u_partialCount; i += WORKGROUP_SIZE) sum += partials[i];
    s_sum[gl_LocalInvocationIndex] = sum;
    barrier();
    for (uint stride = WORKGROUP_SIZE / 2u; stride > 0u; stride >>= 1u) {
        if (gl_LocalInvocationIndex < stride)
            s_sum[gl_LocalInvocationIndex] += s_sum[gl_LocalInvocationIndex + stride];
        barrier();
    }
    if (gl_LocalInvocationIndex == 0u)
        result[0] = floatBitsToUint(s_sum[0] / max(1.0, 3.0 * float(u_pixelCount)));
}
