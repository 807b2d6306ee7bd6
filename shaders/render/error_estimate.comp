// Reference-free error of the image so far (DESIGN.md "Progress"). Even and odd
// passes are independent estimates E and O of the same image, means of n_E and n_O
// samples of variance s^2, so Var(E - O) = s^2 (1/n_E + 1/n_O) and the mean M of all
// has Var(M) = s^2 / (n_E + n_O) = Var(E - O) n_E n_O / (n_E + n_O)^2 per pixel
// (a quarter for equal halves; they differ when photon maps serve several eye
// samples, render/eye_sample_schedule.h), and
//   relMSE ~ mean over pixels and channels of (E - O)^2 n_E n_O / ((n_E + n_O)^2 (M^2 + 0.01)),
// the same relative MSE the benchmarks measure against a reference. It measures
// variance only: the bias of a photon map shows in neither E nor O alone.
// Step 1 of 2: one partial sum per work group (shared-memory tree), a band of the
// image at a time (the band's ranges of the sums bound; render/image_bands.h).
//   in:  ACCUMULATION (even sum), ACCUMULATION_ODD (odd sum)
//   out: RESOLVED[group] (the partial sums; the buffer is reused as scratch)
#include "lib/dispatch.glsl"
#include "shared/bindings.h"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_ACCUMULATION) readonly buffer Even { float evenSum[]; };
layout(std430, binding = BINDING_ACCUMULATION_ODD) readonly buffer Odd { float oddSum[]; };
layout(std430, binding = BINDING_RESOLVED) writeonly buffer Partials { float partials[]; };

uniform uint u_pixelCount;
uniform uint u_evenPasses;
uniform uint u_oddPasses;
uniform uint u_firstPartial;  // this band's first partial (render/image_bands.h)

shared float s_sum[WORKGROUP_SIZE];

void main() {
    uint p = globalIndex();
    float term = 0.0;
    if (p < u_pixelCount && u_evenPasses > 0u && u_oddPasses > 0u) {
        float n = float(u_evenPasses + u_oddPasses);
        float halfShare = float(u_evenPasses) * float(u_oddPasses) / (n * n);
        for (uint c = 0u; c < 3u; ++c) {
            float e = evenSum[3u * p + c] / float(u_evenPasses);
            float o = oddSum[3u * p + c] / float(u_oddPasses);
            float m = (evenSum[3u * p + c] + oddSum[3u * p + c]) / float(u_evenPasses + u_oddPasses);
            term += (e - o) * (e - o) * halfShare / (m * m + 0.01);
        }
    }
    s_sum[gl_LocalInvocationIndex] = term;
    barrier();
    for (uint stride = WORKGROUP_SIZE / 2u; stride > 0u; stride >>= 1u) {
        if (gl_LocalInvocationIndex < stride)
            s_sum[gl_LocalInvocationIndex] += s_sum[gl_LocalInvocationIndex + stride];
        barrier();
    }
    if (gl_LocalInvocationIndex == 0u)
        partials[u_firstPartial + gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x] = s_sum[0];
}
