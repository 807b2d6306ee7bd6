// The scene's shading arrays, split into storage blocks like the geometry
// (lib/scene_buffers.glsl says how): shadingAt(triangle) gives the corners' vertex
// indices and the material, vertexAt(vertex) the vertex's normal and uv.
//   in: SHADING (GpuTriangleShading), VERTICES (GpuVertex)
#ifndef PF_LIB_SCENE_SHADING_BUFFERS_GLSL
#define PF_LIB_SCENE_SHADING_BUFFERS_GLSL

#include "shared/types.h"
#include "shared/bindings.h"


// per-triangle vertex indices (GpuTriangleShading)
#ifndef PF_SHADING_CHUNKS
#define PF_SHADING_CHUNKS 1
#define PF_SHADING_CHUNK_SHIFT 31
#endif
layout(std430, binding = BINDING_SHADING) readonly buffer Shading { GpuTriangleShading shading[]; };
#if PF_SHADING_CHUNKS > 1
layout(std430, binding = BINDING_SHADING_CHUNK + 0) readonly buffer Shading1 { GpuTriangleShading shading1[]; };
#endif
#if PF_SHADING_CHUNKS > 2
layout(std430, binding = BINDING_SHADING_CHUNK + 1) readonly buffer Shading2 { GpuTriangleShading shading2[]; };
#endif
#if PF_SHADING_CHUNKS > 3
layout(std430, binding = BINDING_SHADING_CHUNK + 2) readonly buffer Shading3 { GpuTriangleShading shading3[]; };
#endif
#if PF_SHADING_CHUNKS > 4
layout(std430, binding = BINDING_SHADING_CHUNK + 3) readonly buffer Shading4 { GpuTriangleShading shading4[]; };
#endif
#if PF_SHADING_CHUNKS > 5
layout(std430, binding = BINDING_SHADING_CHUNK + 4) readonly buffer Shading5 { GpuTriangleShading shading5[]; };
#endif
GpuTriangleShading shadingAt(uint i) {
#if PF_SHADING_CHUNKS == 1
    return shading[i];
#else
    uint j = i & ((1u << PF_SHADING_CHUNK_SHIFT) - 1u);
    switch (i >> PF_SHADING_CHUNK_SHIFT) {
#if PF_SHADING_CHUNKS > 1
    case 1u: return shading1[j];
#endif
#if PF_SHADING_CHUNKS > 2
    case 2u: return shading2[j];
#endif
#if PF_SHADING_CHUNKS > 3
    case 3u: return shading3[j];
#endif
#if PF_SHADING_CHUNKS > 4
    case 4u: return shading4[j];
#endif
#if PF_SHADING_CHUNKS > 5
    case 5u: return shading5[j];
#endif
    default: return shading[j];
    }
#endif
}

// vertex shading data (GpuVertex)
#ifndef PF_VERTEX_CHUNKS
#define PF_VERTEX_CHUNKS 1
#define PF_VERTEX_CHUNK_SHIFT 31
#endif
layout(std430, binding = BINDING_VERTICES) readonly buffer Vertices { GpuVertex vertices[]; };
#if PF_VERTEX_CHUNKS > 1
layout(std430, binding = BINDING_VERTICES_CHUNK + 0) readonly buffer Vertices1 { GpuVertex vertices1[]; };
#endif
#if PF_VERTEX_CHUNKS > 2
layout(std430, binding = BINDING_VERTICES_CHUNK + 1) readonly buffer Vertices2 { GpuVertex vertices2[]; };
#endif
#if PF_VERTEX_CHUNKS > 3
layout(std430, binding = BINDING_VERTICES_CHUNK + 2) readonly buffer Vertices3 { GpuVertex vertices3[]; };
#endif
#if PF_VERTEX_CHUNKS > 4
layout(std430, binding = BINDING_VERTICES_CHUNK + 3) readonly buffer Vertices4 { GpuVertex vertices4[]; };
#endif
#if PF_VERTEX_CHUNKS > 5
layout(std430, binding = BINDING_VERTICES_CHUNK + 4) readonly buffer Vertices5 { GpuVertex vertices5[]; };
#endif
GpuVertex vertexAt(uint i) {
#if PF_VERTEX_CHUNKS == 1
    return vertices[i];
#else
    uint j = i & ((1u << PF_VERTEX_CHUNK_SHIFT) - 1u);
    switch (i >> PF_VERTEX_CHUNK_SHIFT) {
#if PF_VERTEX_CHUNKS > 1
    case 1u: return vertices1[j];
#endif
#if PF_VERTEX_CHUNKS > 2
    case 2u: return vertices2[j];
#endif
#if PF_VERTEX_CHUNKS > 3
    case 3u: return vertices3[j];
#endif
#if PF_VERTEX_CHUNKS > 4
    case 4u: return vertices4[j];
#endif
#if PF_VERTEX_CHUNKS > 5
    case 5u: return vertices5[j];
#endif
    default: return vertices[j];
    }
#endif
}

#endif
