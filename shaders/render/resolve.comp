// The image so far: the mean of all passes, (even sum + odd sum) / passes, in linear
// radiance, as written to EXR.
//   in:  ACCUMULATION (even sum), ACCUMULATION_ODD (odd sum)
//   out: RESOLVED[3 * pixel + c]
#include "lib/dispatch.glsl"
#include "shared/bindings.h"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_ACCUMULATION) readonly buffer Even { float evenSum[]; };
layout(std430, binding = BINDING_ACCUMULATION_ODD) readonly buffer Odd { float oddSum[]; };
layout(std430, binding = BINDING_RESOLVED) writeonly buffer Resolved { float resolved[]; };

uniform uint u_pixelCount;
uniform uint u_passes;

void main() {
    uint i = globalIndex();
    if (i >= 3u * u_pixelCount) return;
    resolved[i] = u_passes == 0u ? 0.0 : (evenSum[i] + oddSum[i]) / float(u_passes);
}
