// Counter-based random numbers: a PCG hash (Jarzynski & Olano, "Hash Functions for
// GPU Rendering", JCGT 2020) seeded from (job seed, pass, pixel, bounce), so that any
// pass of any pixel can be recomputed alone and one seed gives one image.
#ifndef PF_LIB_RNG_GLSL
#define PF_LIB_RNG_GLSL

uint pcgHash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

struct Rng {
    uint state;
};

Rng rngCreate(uint seed, uint pass, uint pixel, uint bounce) {
    return Rng(pcgHash(pixel ^ pcgHash(pass ^ pcgHash(bounce ^ pcgHash(seed)))));
}

// Uniform in [0, 1): 24 random bits, so 1.0 is never returned.
float rngNext(inout Rng rng) {
    rng.state = rng.state * 747796405u + 2891336453u;
    uint word = ((rng.state >> ((rng.state >> 28u) + 4u)) ^ rng.state) * 277803737u;
    word = (word >> 22u) ^ word;
    return float(word >> 8u) * (1.0 / 16777216.0);
}

vec2 rngNext2(inout Rng rng) {
    float a = rngNext(rng);
    return vec2(a, rngNext(rng));
}

#endif
