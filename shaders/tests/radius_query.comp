// Test shader: one fixed-radius gather and estimate (lib/radiance_estimate.glsl,
// Purcell et al. 2003, §2.3) per query, for comparison with the CPU brute force
// (worker/photons/knn_reference.h).
// In (BINDING_TEST_IN): per query vec4 position (w = radius), vec4 normal (xyz, 0 = no
// surface filter; w unused). Photon map: the grid buffers of lib/photon_grid.glsl.
// Out (BINDING_TEST_OUT): per query 12 uints: [0] count, [1] truncated (0/1),
// [2..4] Σ Φ_p rgb, [5..7] Σ Φ_p (1 − d_p/r) rgb, [8..10] estimateRadianceRadius() rgb
// (floats as bits), [11] 0. The photons themselves are not listed (a gather may find
// any number); count and the flux sums of distinct random powers identify the set.
// Uniforms: u_count queries, u_flagMask, u_flagValue, u_coneFilter (0/1), u_albedo.
#include "lib/dispatch.glsl"
#include "lib/radiance_estimate.glsl"

#define RADIUS_RESULT_STRIDE 12u

layout(local_size_x = WORKGROUP_SIZE) in;

struct RadiusQuery {
    vec4 position;
    vec4 normal;
};
layout(std430, binding = BINDING_TEST_IN) readonly buffer Queries {
    RadiusQuery queries[];
};
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Results { uint results[]; };

uniform uint u_count;
uniform uint u_flagMask;
uniform uint u_flagValue;
uniform uint u_coneFilter;
uniform float u_albedo;

void writeVec3(uint at, vec3 v) {
    results[at + 0u] = floatBitsToUint(v.r);
    results[at + 1u] = floatBitsToUint(v.g);
    results[at + 2u] = floatBitsToUint(v.b);
}

void main() {
    uint q = globalIndex();
    if (q >= u_count) return;
    vec3 x = queries[q].position.xyz;
    float radius = queries[q].position.w;
    vec3 n = queries[q].normal.xyz;
    bool cone = u_coneFilter != 0u;
    uint base = q * RADIUS_RESULT_STRIDE;
    PhotonGather g = gatherPhotons(x, n, radius, u_flagMask, u_flagValue);
    results[base + 0u] = g.count;
    results[base + 1u] = g.truncated ? 1u : 0u;
    writeVec3(base + 2u, g.flux);
    writeVec3(base + 5u, g.coneFlux);
    vec3 albedo = vec3(u_albedo);
    vec3 radiance =
        estimateRadianceRadius(x, n, albedo, radius, cone, u_flagMask, u_flagValue);
    writeVec3(base + 8u, radiance);
    results[base + 11u] = 0u;
}
