// The per-pass constants block (GpuFrame, worker/render/renderer.cpp fills it).
#ifndef PF_LIB_FRAME_GLSL
#define PF_LIB_FRAME_GLSL

#include "shared/types.h"
#include "shared/bindings.h"

layout(std140, binding = BINDING_FRAME) uniform FrameBlock {
    GpuFrame frame;
};

uint imageWidth() { return frame.image.x; }
uint imageHeight() { return frame.image.y; }
uint passIndex() { return frame.image.z; }
uint jobSeed() { return frame.image.w; }
uint maxDepth() { return frame.counts.z; }
// The pixels' stratified sets (lib/pixel_sequence.glsl): the sample's index in its half
// of the error estimate, and the half.
uint sequenceSample() { return frame.sequence.x; }
uint sequenceHalf() { return frame.sequence.y; }

#endif
