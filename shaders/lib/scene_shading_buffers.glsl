// The scene's shading arrays, a storage block or a buffer texture each like the
// geometry (lib/scene_buffers.glsl says when and why): shadingAt(triangle) gives the
// corners' vertex indices and the material, vertexAt(vertex) the vertex's normal and uv.
//   in: SHADING (GpuTriangleShading), VERTICES (GpuVertex), or their TEXUNITs
#ifndef PF_LIB_SCENE_SHADING_BUFFERS_GLSL
#define PF_LIB_SCENE_SHADING_BUFFERS_GLSL

#include "shared/types.h"
#include "shared/bindings.h"

// per-triangle vertex indices and material (GpuTriangleShading: 1 texel)
#ifndef PF_SHADING_TEXELS
#define PF_SHADING_TEXELS 0
#endif
#if PF_SHADING_TEXELS
layout(binding = TEXUNIT_SHADING) uniform usamplerBuffer shadingTexels;
GpuTriangleShading shadingAt(uint i) {
    int k = int(1u * i);
    GpuTriangleShading s;
    s.meta = texelFetch(shadingTexels, k + 0);
    return s;
}
#else
layout(std430, binding = BINDING_SHADING) readonly buffer Shading { GpuTriangleShading shading[]; };
GpuTriangleShading shadingAt(uint i) { return shading[i]; }
#endif

// vertex normals and uvs (GpuVertex: 1 texel)
#ifndef PF_VERTEX_TEXELS
#define PF_VERTEX_TEXELS 0
#endif
#if PF_VERTEX_TEXELS
layout(binding = TEXUNIT_VERTICES) uniform usamplerBuffer verticesTexels;
GpuVertex vertexAt(uint i) {
    int k = int(1u * i);
    uvec4 w = texelFetch(verticesTexels, k + 0);
    GpuVertex v;
    v.normal = w.x;
    v.tangent = w.y;
    v.uv = uintBitsToFloat(w.zw);
    return v;
}
#else
layout(std430, binding = BINDING_VERTICES) readonly buffer Vertices { GpuVertex vertices[]; };
GpuVertex vertexAt(uint i) { return vertices[i]; }
#endif

#endif
