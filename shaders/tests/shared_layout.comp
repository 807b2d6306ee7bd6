// Test shader: writes one instance of every struct in shared/types.h, each word
// numbered in declaration order (k, k+1, ...), so that the C++ side can check that
// its offsets are the ones GLSL's std430 gives. Used by
// tests/gpu/gl/shared_layout_test.cpp.
#include "shared/types.h"
#include "shared/photon_types.h"
#include "shared/bindings.h"

layout(local_size_x = 1) in;

layout(std430, binding = 24) writeonly buffer O0 { GpuTriangle triangle; };
layout(std430, binding = 25) writeonly buffer O1 { GpuTriangleShading shading; GpuVertex vertex; };
layout(std430, binding = 26) writeonly buffer O2 { GpuBvhNode node; };
layout(std430, binding = 27) writeonly buffer O3 { GpuMaterial material; };
layout(std430, binding = 28) writeonly buffer O4 { GpuLight light; };
layout(std430, binding = 29) writeonly buffer O5 { GpuTexture texture; GpuLightPortal portal; };
layout(std430, binding = 30) writeonly buffer O6 { GpuFrame frame; };
layout(std430, binding = 31) writeonly buffer O7 { GpuRay ray; };
layout(std430, binding = 32) writeonly buffer O8 { GpuHit hit; };
layout(std430, binding = 33) writeonly buffer O9 { GpuShadowRay shadowRay; };
layout(std430, binding = 34) writeonly buffer O10 { GpuQueue queue; };
layout(std430, binding = 35) writeonly buffer O11 { GpuStats stats; };
layout(std430, binding = 36) writeonly buffer O12 { GpuPhoton photon; };
layout(std430, binding = 37) writeonly buffer O13 { GpuPhotonGrid grid; };
layout(std430, binding = 38) writeonly buffer O14 { GpuEstimateQuery query; };
// GpuFirstHitPixel shares the block of GpuSppmPixel (a shader has 16 blocks).
layout(std430, binding = 39) writeonly buffer O15 { GpuSppmPixel sppm; GpuFirstHitPixel firstHit; };

vec4 f4(uint k) { return vec4(k, k + 1u, k + 2u, k + 3u); }
uvec4 u4(uint k) { return uvec4(k, k + 1u, k + 2u, k + 3u); }

void main() {
    triangle.v0 = f4(0u); triangle.v1 = f4(4u); triangle.v2 = f4(8u);
    shading.meta = u4(0u);
    vertex.normal = 0u; vertex.tangent = 1u; vertex.uv = vec2(2.0, 3.0);
    node.boundsMin = f4(0u); node.boundsMax = f4(4u);
    material.baseColor = f4(0u); material.emission = f4(4u); material.lobes = f4(8u);
    material.meta = u4(12u); material.layer = f4(16u); material.volume = f4(20u);
    material.textures = u4(24u);
    light.position = f4(0u); light.direction = f4(4u); light.radiance = f4(8u);
    light.params = f4(12u); light.meta = u4(16u);
    texture.info = u4(0u); texture.uvRow0 = f4(4u); texture.uvRow1 = f4(8u);
    portal.corner = f4(0u); portal.edgeU = f4(4u); portal.edgeV = f4(8u);
    frame.worldFromCamera = mat4(f4(0u), f4(4u), f4(8u), f4(12u));
    frame.camera = f4(16u); frame.image = u4(20u); frame.counts = u4(24u);
    frame.sceneBoundsMin = f4(28u); frame.sceneBoundsMax = f4(32u);
    ray.origin = f4(0u); ray.direction = f4(4u); ray.throughput = f4(8u); ray.meta = u4(12u);
    hit.t = 0.0; hit.triangle = 1u; hit.b1 = 2.0; hit.b2 = 3.0;
    shadowRay.origin = f4(0u); shadowRay.direction = f4(4u); shadowRay.contribution = f4(8u);
    shadowRay.meta = u4(12u);
    queue.rayCount = 0u; queue.nextRayCount = 1u; queue.shadowCount = 2u; queue.estimateCount = 3u;
    queue.rayDispatch = u4(4u); queue.shadowDispatch = u4(8u); queue.estimateDispatch = u4(12u);
    photon.position = f4(0u); photon.power = f4(4u); photon.direction = f4(8u);
    grid.origin = f4(0u); grid.dims = u4(4u); grid.counts = u4(8u);
    query.position = f4(0u); query.normal = f4(4u); query.weight = f4(8u); query.meta = u4(12u);
    query.outgoing = f4(16u); query.brdfBase = f4(20u); query.brdfLayer = f4(24u);
    query.wallNormals = u4(28u); query.wallDistances = f4(32u);
    sppm.tau = f4(0u); sppm.count = f4(4u);
    firstHit.normalDepth = f4(0u); firstHit.positionHits = f4(4u); firstHit.albedo = f4(8u); firstHit.index = f4(12u);
    firstHit.denoisingNormal = f4(16u);
    stats.nonFiniteSamples = 0u; stats.raysTraced = 1u; stats.shadowRaysTraced = 2u; stats.truncatedSearches = 3u; stats.causticEstimatesLit = 4u;
}
