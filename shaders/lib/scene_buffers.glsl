// The scene's traversal arrays, read through one function each: triangleAt, bvhNodeAt
// (and bvhEmpty) here, shadingAt and vertexAt in lib/scene_shading_buffers.glsl.
// Every one is a buffer texture over the array's bytes (usamplerBuffer, RGBA32UI
// texels, uintBitsToFloat), read with texelFetch, never a storage block:
//  - it is the fast path for reads whose address differs from lane to lane, which is
//    every read of a traversal. On llvmpipe (Mesa 22.3) a storage-block load at a
//    divergent address is a loop over the lanes, a buffer-texture fetch one gather:
//    the traversal ran 2.5-4.3x faster the day it moved (bench/README.md, "Scene
//    arrays as buffer textures"). On GPUs it is the read-only texture path that GPU
//    ray tracers used for nodes and triangles (Aila and Laine 2009); since Volta it
//    shares the L1 with plain loads, so expect it no slower there (not measured: no
//    GPU was lent to this work).
//  - a buffer texture holds GL_MAX_TEXTURE_BUFFER_SIZE texels (2^27 on llvmpipe and
//    NVIDIA: 2 GiB), where OpenGL guarantees a storage block only 128 MiB, and it takes
//    a texture unit, not one of the 16 storage blocks a compute shader may declare
//    (which the wavefront passes nearly use up).
//   in: TEXUNIT_TRIANGLES (GpuTriangle: 3 texels), TEXUNIT_BVH_NODES (GpuWideBvhNode:
//       4 texels), bound by worker/render/gpu_scene.cpp
#ifndef PF_LIB_SCENE_BUFFERS_GLSL
#define PF_LIB_SCENE_BUFFERS_GLSL

#include "shared/types.h"
#include "shared/bindings.h"

layout(binding = TEXUNIT_TRIANGLES) uniform usamplerBuffer trianglesTexels;
GpuTriangle triangleAt(uint i) {
    int k = int(3u * i);
    GpuTriangle t;
    t.v0 = uintBitsToFloat(texelFetch(trianglesTexels, k + 0));
    t.v1 = uintBitsToFloat(texelFetch(trianglesTexels, k + 1));
    t.v2 = uintBitsToFloat(texelFetch(trianglesTexels, k + 2));
    return t;
}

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

// Whether the scene has a BVH at all: an empty scene's node buffer is its 16-byte
// minimum (gl::Buffer), one texel, less than a node.
bool bvhEmpty() { return textureSize(bvhNodesTexels) < 4; }

#endif
