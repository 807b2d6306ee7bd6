// Stratified numbers for photon paths (bench/README.md "Stratified photons"). Each pass's
// photons of one kind (regular, aimed caustic) take the numbers that place them — the
// point on the light or its emission disc, the emission direction, the first two diffuse
// bounces' survival and direction — from a scrambled Sobol' set (lib/sobol.glsl) indexed
// by the photon's index within the pass, instead of independent random numbers. Each
// photon's path has the density it had, so each pass stays unbiased; a pass's photons
// cover those dimensions evenly, and with that where they land: the maps' density has
// less of the low-frequency error that shows as blotches and soft caustic noise.
// The emission and the first bounce share one six-dimensional set (dimensions 0 to 5,
// see PHOTON_SEQUENCE_*); the second bounce pads with a set of its own, as pbrt-v4's
// PaddedSobolSampler does beyond what one set stratifies well.
#ifndef PF_LIB_PHOTON_SEQUENCE_GLSL
#define PF_LIB_PHOTON_SEQUENCE_GLSL

#include "lib/sobol.glsl"

// The set of one pass's photons of one kind (0 regular, 1 aimed caustic); `set` 0 is
// the one whose dimensions a photon's emission and first bounce share, the others pad.
uint sequenceSeed(uint seed, uint pass, uint kind, uint set) {
    return pcgHash(set ^ pcgHash(kind ^ pcgHash(pass ^ pcgHash(seed ^ 0x5eb1e5e1u))));
}

// Pairs of set 0 (sequencePair's `pair`), ordered so that the numbers that decide
// where a photon is stored first are stratified together: a sun's point on its disc and
// the first diffuse bounce's survival and direction are dimensions 0 to 3 (a sun photon
// is stored after its first bounce, as direct light comes from shadow rays), an area
// light's point, that bounce and its direction 0 to 5.
#define PHOTON_SEQUENCE_POSITION 0u
#define PHOTON_SEQUENCE_FIRST_BOUNCE 1u
#define PHOTON_SEQUENCE_DIRECTION 2u
// Bounce 1 (a photon's second) takes its own set's first pair; later bounces draw from
// the photon's random stream.
#define PHOTON_SEQUENCE_BOUNCES 2u

// Photon `photon`'s numbers (GpuRay.meta.x: its index within the pass, bit 31 set for
// aimed caustic photons) for its diffuse bounce `bounce` (< PHOTON_SEQUENCE_BOUNCES).
vec2 photonBounceNumbers(uint seed, uint pass, uint photon, uint bounce) {
    uint set = sequenceSeed(seed, pass, photon >> 31u, bounce);
    return sequencePair(photon & 0x7fffffffu, set, bounce == 0u ? PHOTON_SEQUENCE_FIRST_BOUNCE : 0u);
}

#endif
