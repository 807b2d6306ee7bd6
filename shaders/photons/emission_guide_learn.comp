// Learns every emission guide from its pass's useful stores (issue 32;
// worker/photons/emission_guide.h): one work group a guide. A cell's usefulness is
// what its photons found useful over the density they were emitted with (count /
// density estimates the cell's useful fraction times the photons a uniform emission
// would have sent through it), summed over the passes; the next pass samples
//   p(cell) = EMISSION_GUIDE_UNIFORM / CELLS + (1 - EMISSION_GUIDE_UNIFORM) usefulness / sum,
// or uniformly until the guide has seen EMISSION_GUIDE_MIN_USEFUL useful stores.
// Fixed order throughout (each thread its own run of cells, the runs' sums scanned by
// one thread), so one seed still gives one image.
//   in/out: GUIDE_COUNTS (read, then zeroed), GUIDE_LEARNED, GUIDE_TABLE (cdf, density),
//           GUIDE_STATS (the pass's per-guide useful stores added to the all-pass ones)
#include "shared/bindings.h"
#include "shared/emission_guide.h"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_GUIDE_TABLE) restrict buffer GuideTable { vec2 guideTable[]; };
layout(std430, binding = BINDING_GUIDE_COUNTS) restrict buffer Counts { uint guideCounts[]; };
layout(std430, binding = BINDING_GUIDE_LEARNED) restrict buffer Learned { float learned[]; };
layout(std430, binding = BINDING_GUIDE_STATS) restrict buffer Stats { uint guideStats[]; };

uniform uint u_guides;
uniform float u_keep;  // weight of what the passes before taught (1; less after a camera move)

#define CELLS_PER_THREAD (EMISSION_GUIDE_CELLS / WORKGROUP_SIZE)

shared float s_run[WORKGROUP_SIZE];
shared float s_before[WORKGROUP_SIZE];
shared float s_total;
shared uint s_seen;

void main() {
    uint guide = gl_WorkGroupID.x, t = gl_LocalInvocationIndex;
    uint first = guide * uint(EMISSION_GUIDE_CELLS) + t * uint(CELLS_PER_THREAD);
    float run = 0.0;
    for (uint k = 0u; k < uint(CELLS_PER_THREAD); ++k) {
        uint c = first + k;
        uint n = guideCounts[c];
        guideCounts[c] = 0u;
        float density = guideTable[c].y;
        float a = learned[c] * u_keep + (n > 0u && density > 0.0 ? float(n) / density : 0.0);
        learned[c] = a;
        run += a;
    }
    s_run[t] = run;
    barrier();
    if (t == 0u) {
        float sum = 0.0;
        for (uint j = 0u; j < uint(WORKGROUP_SIZE); ++j) {
            s_before[j] = sum;
            sum += s_run[j];
        }
        s_total = sum;
        uint all = GUIDE_STAT_PER_GUIDE + u_guides + guide;
        guideStats[all] += guideStats[GUIDE_STAT_PER_GUIDE + guide];
        s_seen = guideStats[all];
    }
    barrier();
    const float cells = float(EMISSION_GUIDE_CELLS);
    bool learnedEnough = s_seen >= EMISSION_GUIDE_MIN_USEFUL && s_total > 0.0;
    float uniformShare = learnedEnough ? float(EMISSION_GUIDE_UNIFORM) : 1.0;
    float learnedScale = learnedEnough ? (1.0 - float(EMISSION_GUIDE_UNIFORM)) / s_total : 0.0;
    float cdf = uniformShare * float(t * uint(CELLS_PER_THREAD)) / cells + learnedScale * s_before[t];
    for (uint k = 0u; k < uint(CELLS_PER_THREAD); ++k) {
        uint c = first + k;
        float p = uniformShare / cells + learnedScale * learned[c];
        cdf += p;
        bool last = t == uint(WORKGROUP_SIZE) - 1u && k == uint(CELLS_PER_THREAD) - 1u;
        guideTable[c] = vec2(last ? 1.0 : cdf, p * cells);
    }
}
