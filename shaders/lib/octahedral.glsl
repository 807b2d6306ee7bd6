// Unit vectors in 32 bits: the octahedral map (Meyer, Sander, Ray and Zwicker,
// "On Floating-Point Normal Vectors", EGSR 2010; Cigolle et al., "A Survey of
// Efficient Representations for Independent Unit Vectors", JCGT 3(2), 2014), two
// snorm16. The largest angular error is about 1.2e-4 rad (0.007 degrees; measured by
// tests/unit/render/scene_layout_test.cpp), far below what shading shows.
// The encoder is worker/render/octahedral.h (the CPU packs, the GPU only decodes).
#ifndef PF_LIB_OCTAHEDRAL_GLSL
#define PF_LIB_OCTAHEDRAL_GLSL

vec3 octahedralDecode(uint bits) {
    vec2 e = unpackSnorm2x16(bits);
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.xy += mix(vec2(t), vec2(-t), greaterThanEqual(n.xy, vec2(0.0)));
    return normalize(n);
}

#endif
