// Unit vectors in 32 bits: the octahedral map (Meyer, Sander, Ray and Zwicker,
// "On Floating-Point Normal Vectors", EGSR 2010; Cigolle et al., "A Survey of
// Efficient Representations for Independent Unit Vectors", JCGT 3(2), 2014), two
// snorm16. The largest angular error is about 1.2e-4 rad (0.007 degrees; measured by
// tests/unit/render/scene_layout_test.cpp), far below what shading shows.
// The CPU's encoder is worker/render/octahedral.h (it packs the scene's normals, picking
// the nearest of the four lattice points); the GPU's, octahedralEncode below, rounds, for
// the planes of the walls beside a photon-map query (lib/gather_walls.glsl).
#ifndef PF_LIB_OCTAHEDRAL_GLSL
#define PF_LIB_OCTAHEDRAL_GLSL

vec3 octahedralDecode(uint bits) {
    vec2 e = unpackSnorm2x16(bits);
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.xy += mix(vec2(t), vec2(-t), greaterThanEqual(n.xy, vec2(0.0)));
    return normalize(n);
}

// A unit vector into the two snorm16 octahedralDecode reads.
uint octahedralEncode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 e = n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * mix(vec2(-1.0), vec2(1.0), greaterThanEqual(n.xy, vec2(0.0)));
    return packSnorm2x16(e);
}

#endif
