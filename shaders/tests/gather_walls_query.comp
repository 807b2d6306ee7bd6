// Test shader: lib/gather_walls.glsl and lib/gather_radius.glsl's findGatherWalls for
// tests/gpu/photons/gather_walls_test.cpp. Per query: the walls found against the bound
// BVH (or none where u_findWalls is 0), then a fixed-radius gather of the bound photon
// map (lib/radiance_estimate.glsl) that leaves out the photons beyond them, and the part
// of the disc before them.
//   in:  TEST_IN WallQuery[u_count]; the scene's triangles and nodes
//        (lib/scene_buffers.glsl); the photon grid (lib/photon_grid.glsl)
//   out: TEST_OUT per query 12 words: [0] walls found, [1] photons gathered,
//        [2] truncated (0/1), [3..5] their flux Σ Φ_p rgb, [6] the disc's fraction,
//        [7..10] the first wall's normal xyz and distance, [11] 0 (floats as bits)
#include "lib/dispatch.glsl"
#include "lib/gather_radius.glsl"
#include "lib/radiance_estimate.glsl"

#define WALL_RESULT_STRIDE 12u

struct WallQuery {
    vec4 position;  // xyz, w offset scale
    vec4 normal;    // xyz unit geometric normal, w the gather radius
    vec4 options;   // x the rays' angle, y how far walls are looked for, z the cover distance
};

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TEST_IN) readonly buffer Queries { WallQuery queries[]; };
layout(std430, binding = BINDING_TEST_OUT) writeonly buffer Results { uint results[]; };
uniform uint u_count;
uniform uint u_findWalls;

void main() {
    uint i = globalIndex();
    if (i >= u_count) return;
    WallQuery q = queries[i];
    uvec4 normals = uvec4(0u);
    vec4 distances = vec4(0.0);
    if (u_findWalls != 0u)
        findGatherWalls(q.position.xyz, q.normal.xyz, q.position.w, q.options.y, q.options.z, q.options.x, normals,
                        distances);
    loadGatherWalls(normals, distances);
    float radius = q.normal.w;
    PhotonGather g = gatherPhotons(q.position.xyz, q.normal.xyz, radius, 0u, 0u);
    uint base = i * WALL_RESULT_STRIDE;
    results[base + 0u] = gatherWallCount;
    results[base + 1u] = g.count;
    results[base + 2u] = g.truncated ? 1u : 0u;
    results[base + 3u] = floatBitsToUint(g.flux.r);
    results[base + 4u] = floatBitsToUint(g.flux.g);
    results[base + 5u] = floatBitsToUint(g.flux.b);
    results[base + 6u] = floatBitsToUint(gatherWallsDiscFraction(q.normal.xyz, radius));
    vec4 first = gatherWallCount > 0u ? gatherWalls[0] : vec4(0.0);
    results[base + 7u] = floatBitsToUint(first.x);
    results[base + 8u] = floatBitsToUint(first.y);
    results[base + 9u] = floatBitsToUint(first.z);
    results[base + 10u] = floatBitsToUint(first.w);
    results[base + 11u] = 0u;
}
