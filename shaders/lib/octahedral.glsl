// Unit vectors in 32 bits: the octahedral map (Meyer, Sander, Ray and Zwicker,
// "On Floating-Point Normal Vectors", EGSR 2010; Cigolle et al., "A Survey of
// Efficient Representations for Independent Unit Vectors", JCGT 3(2), 2014), two
// snorm16. The largest angular error is about 1.2e-4 rad (0.007 degrees; measured by
// tests/unit/render/scene_layout_test.cpp), far below what shading shows.
// The scene's normals are packed by worker/render/octahedral.h (which keeps the nearest
// of the four snorm16 points around the projection); octahedralEncode here rounds
// plainly, for directions a pass hands to a later one (the estimate's geometric normal).
#ifndef PF_LIB_OCTAHEDRAL_GLSL
#define PF_LIB_OCTAHEDRAL_GLSL

vec3 octahedralDecode(uint bits) {
    vec2 e = unpackSnorm2x16(bits);
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.xy += mix(vec2(t), vec2(-t), greaterThanEqual(n.xy, vec2(0.0)));
    return normalize(n);
}

// A unit vector in 32 bits, plain rounding (error up to about 2.4e-4 rad).
uint octahedralEncode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 e = n.xy;
    if (n.z < 0.0) e = (1.0 - abs(n.yx)) * mix(vec2(-1.0), vec2(1.0), greaterThanEqual(n.xy, vec2(0.0)));
    return packSnorm2x16(e);
}

#endif
