// The scene's large arrays, read through one function each: triangleAt and bvhNodeAt
// here, shadingAt and vertexAt in lib/scene_shading_buffers.glsl. Each array is one buffer object that the host binds as
// PF_<ARRAY>_CHUNKS ranges of 2^PF_<ARRAY>_CHUNK_SHIFT elements (render/scene_layout.h
// chooses both from GL_MAX_SHADER_STORAGE_BLOCK_SIZE at run time and passes them as
// defines), so no array is limited by one storage block: chunk 0 at the array's own
// binding, chunk k at its CHUNK base + k - 1 (shared/bindings.h). With one chunk —
// every scene that fits one block, which on a GPU with a 2 GiB block limit is nearly
// every scene — the function is a plain array read; with more, a switch on the chunk
// index, whose blocks are declared only as far as the variant needs them.
//   in: TRIANGLES, BVH_NODES
#ifndef PF_LIB_SCENE_BUFFERS_GLSL
#define PF_LIB_SCENE_BUFFERS_GLSL

#include "shared/types.h"
#include "shared/bindings.h"

// triangle positions (GpuTriangle)
#ifndef PF_TRIANGLE_CHUNKS
#define PF_TRIANGLE_CHUNKS 1
#define PF_TRIANGLE_CHUNK_SHIFT 31
#endif
layout(std430, binding = BINDING_TRIANGLES) readonly buffer Triangles { GpuTriangle triangles[]; };
#if PF_TRIANGLE_CHUNKS > 1
layout(std430, binding = BINDING_TRIANGLES_CHUNK + 0) readonly buffer Triangles1 { GpuTriangle triangles1[]; };
#endif
#if PF_TRIANGLE_CHUNKS > 2
layout(std430, binding = BINDING_TRIANGLES_CHUNK + 1) readonly buffer Triangles2 { GpuTriangle triangles2[]; };
#endif
#if PF_TRIANGLE_CHUNKS > 3
layout(std430, binding = BINDING_TRIANGLES_CHUNK + 2) readonly buffer Triangles3 { GpuTriangle triangles3[]; };
#endif
#if PF_TRIANGLE_CHUNKS > 4
layout(std430, binding = BINDING_TRIANGLES_CHUNK + 3) readonly buffer Triangles4 { GpuTriangle triangles4[]; };
#endif
#if PF_TRIANGLE_CHUNKS > 5
layout(std430, binding = BINDING_TRIANGLES_CHUNK + 4) readonly buffer Triangles5 { GpuTriangle triangles5[]; };
#endif
GpuTriangle triangleAt(uint i) {
#if PF_TRIANGLE_CHUNKS == 1
    return triangles[i];
#else
    uint j = i & ((1u << PF_TRIANGLE_CHUNK_SHIFT) - 1u);
    switch (i >> PF_TRIANGLE_CHUNK_SHIFT) {
#if PF_TRIANGLE_CHUNKS > 1
    case 1u: return triangles1[j];
#endif
#if PF_TRIANGLE_CHUNKS > 2
    case 2u: return triangles2[j];
#endif
#if PF_TRIANGLE_CHUNKS > 3
    case 3u: return triangles3[j];
#endif
#if PF_TRIANGLE_CHUNKS > 4
    case 4u: return triangles4[j];
#endif
#if PF_TRIANGLE_CHUNKS > 5
    case 5u: return triangles5[j];
#endif
    default: return triangles[j];
    }
#endif
}

// wide BVH nodes (GpuWideBvhNode)
#ifndef PF_BVH_NODE_CHUNKS
#define PF_BVH_NODE_CHUNKS 1
#define PF_BVH_NODE_CHUNK_SHIFT 31
#endif
layout(std430, binding = BINDING_BVH_NODES) readonly buffer BvhNodes { GpuWideBvhNode bvhNodes[]; };
#if PF_BVH_NODE_CHUNKS > 1
layout(std430, binding = BINDING_BVH_NODES_CHUNK + 0) readonly buffer BvhNodes1 { GpuWideBvhNode bvhNodes1[]; };
#endif
#if PF_BVH_NODE_CHUNKS > 2
layout(std430, binding = BINDING_BVH_NODES_CHUNK + 1) readonly buffer BvhNodes2 { GpuWideBvhNode bvhNodes2[]; };
#endif
#if PF_BVH_NODE_CHUNKS > 3
layout(std430, binding = BINDING_BVH_NODES_CHUNK + 2) readonly buffer BvhNodes3 { GpuWideBvhNode bvhNodes3[]; };
#endif
#if PF_BVH_NODE_CHUNKS > 4
layout(std430, binding = BINDING_BVH_NODES_CHUNK + 3) readonly buffer BvhNodes4 { GpuWideBvhNode bvhNodes4[]; };
#endif
#if PF_BVH_NODE_CHUNKS > 5
layout(std430, binding = BINDING_BVH_NODES_CHUNK + 4) readonly buffer BvhNodes5 { GpuWideBvhNode bvhNodes5[]; };
#endif
GpuWideBvhNode bvhNodeAt(uint i) {
#if PF_BVH_NODE_CHUNKS == 1
    return bvhNodes[i];
#else
    uint j = i & ((1u << PF_BVH_NODE_CHUNK_SHIFT) - 1u);
    switch (i >> PF_BVH_NODE_CHUNK_SHIFT) {
#if PF_BVH_NODE_CHUNKS > 1
    case 1u: return bvhNodes1[j];
#endif
#if PF_BVH_NODE_CHUNKS > 2
    case 2u: return bvhNodes2[j];
#endif
#if PF_BVH_NODE_CHUNKS > 3
    case 3u: return bvhNodes3[j];
#endif
#if PF_BVH_NODE_CHUNKS > 4
    case 4u: return bvhNodes4[j];
#endif
#if PF_BVH_NODE_CHUNKS > 5
    case 5u: return bvhNodes5[j];
#endif
    default: return bvhNodes[j];
    }
#endif
}

#endif
