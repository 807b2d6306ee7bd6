// The random stream of one eye-path vertex. Streams are keyed by (job seed, pass,
// pixel, bounce) as rngCreate() says, and the bounce word also carries the radiance
// slot layer: the N final-gather rays of a pixel share its pixel and depth, and with
// the layer left out they drew the same numbers and made the same choices (issue 11).
//   stream = depth + layer * EYE_RNG_LAYER_STRIDE
// with depth < maxDepth <= 64 < stride and layer <= 64 gather rays + 1, so every
// stream stays below the photon streams (0x10000 and up). The eye path's own jitter,
// light and BSDF samples come from its pixel's set over passes instead
// (lib/pixel_sequence.glsl); these streams serve the rest.
#ifndef PF_LIB_EYE_RNG_GLSL
#define PF_LIB_EYE_RNG_GLSL

#include "lib/rng.glsl"

#define EYE_RNG_LAYER_STRIDE 256u

// `layer`: 0 for the eye path itself, j + 1 for final-gather ray j.
Rng eyeVertexRng(uint seed, uint pass, uint pixel, uint depth, uint layer) {
    return rngCreate(seed, pass, pixel, depth + layer * EYE_RNG_LAYER_STRIDE);
}

#endif
