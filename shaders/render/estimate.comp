// Photon-map radiance estimates for the diffuse hits shade queued (Purcell et al.
// 2003, §2.3), one map per dispatch: the map bound to the photon-grid bindings is
// the caustic or the global one (u_mapBit), each with its own k or radius.
//   in:  ESTIMATE_QUERIES[0 .. queue.estimateCount), photon grid buffers
//   out: PASS_RADIANCE[slot] += weight * L_map
// u_estimator: 0 = k nearest within u_radius (kNN-grid), 1 = every photon within
// u_radius (fixed radius; progressive mode shrinks u_radius every pass).
#define WAVEFRONT_ESTIMATES
#define WAVEFRONT_RADIANCE
#include "lib/dispatch.glsl"
#include "lib/wavefront.glsl"
#include "lib/radiance_estimate.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;

uniform uint u_mapBit;
uniform uint u_estimator;
uniform uint u_k;
uniform float u_radius;
uniform uint u_coneFilter;

void main() {
    uint i = globalIndex();
    if (i >= queue.estimateCount) return;
    GpuEstimateQuery q = estimateQueries[i];
    if ((q.meta.y & u_mapBit) == 0u) return;
    bool cone = u_coneFilter != 0u;
    vec3 L = u_estimator == 0u
                 ? estimateRadianceKnn(q.position.xyz, q.normal.xyz, vec3(1.0), u_k, u_radius, cone, 0u, 0u)
                 : estimateRadianceRadius(q.position.xyz, q.normal.xyz, vec3(1.0), u_radius, cone, 0u, 0u);
    passRadiance[q.meta.x].rgb += q.weight.rgb * L;
}
