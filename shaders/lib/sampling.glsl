// Sampling routines with their densities; each has a chi-square test
// (tests/gpu/render/sampling_test.cpp).
#ifndef PF_LIB_SAMPLING_GLSL
#define PF_LIB_SAMPLING_GLSL

const float PI = 3.14159265358979323846;
const float INV_PI = 0.31830988618379067154;

// An orthonormal basis around unit n (Duff et al., "Building an Orthonormal Basis,
// Revisited", JCGT 2017): no normalisation, no branch on a threshold.
void orthonormalBasis(vec3 n, out vec3 t, out vec3 b) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float c = n.x * n.y * a;
    t = vec3(1.0 + s * n.x * n.x * a, s * c, -s * n.x);
    b = vec3(c, s + n.y * n.y * a, -n.y);
}

// Cosine-weighted direction about n; pdf = cos(theta) / pi.
vec3 sampleCosineHemisphere(vec3 n, vec2 u) {
    float r = sqrt(u.x);
    float phi = 2.0 * PI * u.y;
    vec3 t, b;
    orthonormalBasis(n, t, b);
    float z = sqrt(max(0.0, 1.0 - u.x));
    return normalize(t * (r * cos(phi)) + b * (r * sin(phi)) + n * z);
}

// Uniform direction on the sphere; pdf = 1 / (4 pi).
vec3 sampleUniformSphere(vec2 u) {
    float z = 1.0 - 2.0 * u.x;
    float r = sqrt(max(0.0, 1.0 - z * z));
    float phi = 2.0 * PI * u.y;
    return vec3(r * cos(phi), r * sin(phi), z);
}

// Uniform direction in the cone of half-angle acos(cosMax) about n; pdf = 1/(2pi(1-cosMax)).
vec3 sampleUniformCone(vec3 n, float cosMax, vec2 u) {
    float z = 1.0 - u.x * (1.0 - cosMax);
    float r = sqrt(max(0.0, 1.0 - z * z));
    float phi = 2.0 * PI * u.y;
    vec3 t, b;
    orthonormalBasis(n, t, b);
    return normalize(t * (r * cos(phi)) + b * (r * sin(phi)) + n * z);
}

// Uniform barycentrics (b1, b2) on a triangle; pdf = 1 / area.
vec2 sampleTriangleBarycentrics(vec2 u) {
    // Square-root parameterisation (Osada et al. 2002).
    float s = sqrt(u.x);
    return vec2(s * (1.0 - u.y), s * u.y);
}

#endif
