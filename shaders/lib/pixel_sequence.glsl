// Stratified numbers for eye paths over passes (bench/README.md "Stratified eye
// samples"). A pixel's eye path takes the numbers that decide its vertices — the jitter
// inside the pixel, and at each vertex of the eye path itself (not the gather rays) the
// light sample of next-event estimation and a glossy BSDF sample — from scrambled
// Sobol' sets of its own (lib/sobol.glsl) indexed by its sample count, instead of new
// random numbers each pass. Each pass's numbers are still uniform, so each pass stays an
// unbiased sample; over passes a pixel's samples cover the pixel and the lights evenly,
// and its direct light and edges converge faster than 1/passes in squared error.
// Pixels' sets are scrambled independently, so neighbours do not share a pattern.
// The two halves of the error estimate (even and odd passes, or photon passes) have
// independent scrambles and each its own sample count (GpuFrame.sequence): the image is
// the mean of two independent randomized quasi-Monte Carlo replicates, so the halves'
// difference still estimates its error as it does for independent samples.
#ifndef PF_LIB_PIXEL_SEQUENCE_GLSL
#define PF_LIB_PIXEL_SEQUENCE_GLSL

#include "lib/sobol.glsl"

// Sets of a pixel: the camera's (pair 0 the jitter, pair 1's first number the walls'
// angle, lib/gather_walls.glsl) and one per eye-path vertex depth.
#define PIXEL_SEQUENCE_CAMERA 0u
#define PIXEL_SEQUENCE_VERTEX 1u

uint pixelSequenceSeed(uint seed, uint part, uint pixel, uint set) {
    return pcgHash(set ^ pcgHash(pixel ^ pcgHash(part ^ pcgHash(seed ^ 0x3c6ef372u))));
}

// Pair `pair` of pixel `pixel`'s set `set` for its sample `sampleIndex` in half `part`
// (`half` is a reserved word in GLSL).
vec2 pixelSequencePair(uint seed, uint part, uint sampleIndex, uint pixel, uint set, uint pair) {
    return sequencePair(sampleIndex, pixelSequenceSeed(seed, part, pixel, set), pair);
}

// The numbers of an eye-path vertex at `depth`: a light sample (u picks the light, u2
// places the point) and a BSDF sample (three numbers), all of one set.
struct VertexNumbers {
    float lightPick;
    vec2 lightPoint;
    vec3 bsdf;
};

VertexNumbers pixelVertexNumbers(uint seed, uint part, uint sampleIndex, uint pixel, uint depth) {
    uint set = pixelSequenceSeed(seed, part, pixel, PIXEL_SEQUENCE_VERTEX + depth);
    uint i = sequenceIndex(sampleIndex, set);
    vec2 a = sequencePairAt(i, set, 0u), b = sequencePairAt(i, set, 1u), c = sequencePairAt(i, set, 2u);
    return VertexNumbers(b.x, a, vec3(b.y, c));
}

#endif
