// Test shader: one kNN search (lib/knn.glsl, Purcell et al. 2003, §2.3) per query,
// with its Jensen estimate (lib/radiance_estimate.glsl), for comparison with the CPU
// brute force (worker/photons/knn_reference.h).
// In (BINDING_TEST_IN): per query vec4 position (w = maxRadius), vec4 normal (xyz, 0 =
// no surface filter; w unused). Photon map: the grid buffers of lib/photon_grid.glsl.
// Out (BINDING_TEST_OUT): per query KNN_RESULT_STRIDE uints:
//   [0] count, [1] truncated (0/1), [2] radius² (float bits), [3..5] radiance rgb
//   (float bits), [6..7] 0, [8..8+count) indices into gridPhotons, nearest first.
// Uniforms: u_count queries, u_k, u_flagMask, u_flagValue, u_coneFilter (0/1),
// u_albedo (grey albedo), u_estimateOnly (1: only estimateRadianceKnn(), writes [3..5]).
#include "lib/dispatch.glsl"
#include "lib/radiance_estimate.glsl"

#define KNN_RESULT_STRIDE (8 + KNN_MAX_K)

layout(local_size_x = WORKGROUP_SIZE) in;

struct KnnQuery {
    vec4 position;
    vec4 normal;
};
layout(std430, binding = BINDING_TEST_IN) readonly buffer Queries { KnnQuery queries[]; };
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Results { uint results[]; };

uniform uint u_count;
uniform uint u_k;
uniform uint u_flagMask;
uniform uint u_flagValue;
uniform uint u_coneFilter;
uniform uint u_estimateOnly;
uniform float u_albedo;

void writeRadiance(uint base, vec3 radiance) {
    results[base + 3u] = floatBitsToUint(radiance.r);
    results[base + 4u] = floatBitsToUint(radiance.g);
    results[base + 5u] = floatBitsToUint(radiance.b);
}

void main() {
    uint q = globalIndex();
    if (q >= u_count) return;
    vec3 x = queries[q].position.xyz;
    float maxRadius = queries[q].position.w;
    vec3 n = queries[q].normal.xyz;
    bool cone = u_coneFilter != 0u;
    uint base = q * uint(KNN_RESULT_STRIDE);
    if (u_estimateOnly != 0u) {
        vec3 albedo = vec3(u_albedo);
        vec3 radiance =
            estimateRadianceKnn(x, n, albedo, u_k, maxRadius, cone, u_flagMask, u_flagValue);
        writeRadiance(base, radiance);
        return;
    }
    float radius2;
    bool truncated;
    uint count =
        knnSearch(x, n, u_k, maxRadius, u_flagMask, u_flagValue, radius2, truncated);
    writeRadiance(base, knnRadianceOfFound(vec3(u_albedo), count, u_k, radius2, cone));
    knnSortByDistance(count);
    results[base + 0u] = count;
    results[base + 1u] = truncated ? 1u : 0u;
    results[base + 2u] = floatBitsToUint(radius2);
    results[base + 6u] = 0u;
    results[base + 7u] = 0u;
    for (uint i = 0u; i < count; ++i) results[base + 8u + i] = knnIndex[i];
}
