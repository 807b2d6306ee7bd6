// The scene's large arrays, read through one function each: triangleAt, bvhNodeAt
// (and bvhEmpty) here, shadingAt and vertexAt in lib/scene_shading_buffers.glsl.
// An array is a storage block when it fits one (GL_MAX_SHADER_STORAGE_BLOCK_SIZE:
// 128 MiB where OpenGL guarantees no more, as on llvmpipe; 2 GiB and up on discrete
// GPUs) and else a buffer texture over the same bytes, read with texelFetch
// (PF_<ARRAY>_TEXELS = 1, set by render/scene_layout.h at run time): a buffer texture
// is limited in texels, GL_MAX_TEXTURE_BUFFER_SIZE (2^27 on llvmpipe and NVIDIA: 2 GiB
// of 16-byte texels), and takes a texture unit, not one of the 16 storage blocks a
// compute shader may have (which the wavefront passes nearly use up). The values are
// the same bits either way (RGBA32UI, uintBitsToFloat), so the traversal gives the
// same hits.
//   in: TRIANGLES, BVH_NODES (storage blocks) or TEXUNIT_TRIANGLES, TEXUNIT_BVH_NODES
#ifndef PF_LIB_SCENE_BUFFERS_GLSL
#define PF_LIB_SCENE_BUFFERS_GLSL

#include "shared/types.h"
#include "shared/bindings.h"

// triangle positions (GpuTriangle: 3 texels)
#ifndef PF_TRIANGLE_TEXELS
#define PF_TRIANGLE_TEXELS 0
#endif
#if PF_TRIANGLE_TEXELS
layout(binding = TEXUNIT_TRIANGLES) uniform usamplerBuffer trianglesTexels;
GpuTriangle triangleAt(uint i) {
    int k = int(3u * i);
    GpuTriangle t;
    t.v0 = uintBitsToFloat(texelFetch(trianglesTexels, k + 0));
    t.v1 = uintBitsToFloat(texelFetch(trianglesTexels, k + 1));
    t.v2 = uintBitsToFloat(texelFetch(trianglesTexels, k + 2));
    return t;
}
#else
layout(std430, binding = BINDING_TRIANGLES) readonly buffer Triangles { GpuTriangle triangles[]; };
GpuTriangle triangleAt(uint i) { return triangles[i]; }
#endif

// wide BVH nodes (GpuWideBvhNode: 4 texels)
#ifndef PF_BVH_NODE_TEXELS
#define PF_BVH_NODE_TEXELS 0
#endif
#if PF_BVH_NODE_TEXELS
layout(binding = TEXUNIT_BVH_NODES) uniform usamplerBuffer bvhNodesTexels;
GpuWideBvhNode bvhNodeAt(uint i) {
    int k = int(4u * i);
    GpuWideBvhNode n;
    n.origin = uintBitsToFloat(texelFetch(bvhNodesTexels, k + 0));
    n.qxy = texelFetch(bvhNodesTexels, k + 1);
    n.qz = texelFetch(bvhNodesTexels, k + 2);
    n.child = texelFetch(bvhNodesTexels, k + 3);
    return n;
}
#else
layout(std430, binding = BINDING_BVH_NODES) readonly buffer BvhNodes { GpuWideBvhNode bvhNodes[]; };
GpuWideBvhNode bvhNodeAt(uint i) { return bvhNodes[i]; }
#endif

// Whether the scene has a BVH at all (an empty scene binds none).
bool bvhEmpty() {
#if PF_BVH_NODE_TEXELS
    return textureSize(bvhNodesTexels) == 0;
#else
    return bvhNodes.length() == 0;
#endif
}

#endif
