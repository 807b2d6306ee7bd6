// The scene's shading arrays, buffer textures like the geometry (lib/scene_buffers.glsl
// says why): shadingAt(triangle) gives the corners' vertex indices and the material,
// vertexAt(vertex) the vertex's normal and uv.
//   in: TEXUNIT_SHADING (GpuTriangleShading: 1 texel), TEXUNIT_VERTICES (GpuVertex:
//       1 texel)
#ifndef PF_LIB_SCENE_SHADING_BUFFERS_GLSL
#define PF_LIB_SCENE_SHADING_BUFFERS_GLSL

#include "shared/types.h"
#include "shared/bindings.h"

layout(binding = TEXUNIT_SHADING) uniform usamplerBuffer shadingTexels;
GpuTriangleShading shadingAt(uint i) {
    GpuTriangleShading s;
    s.meta = texelFetch(shadingTexels, int(i));
    return s;
}

layout(binding = TEXUNIT_VERTICES) uniform usamplerBuffer verticesTexels;
GpuVertex vertexAt(uint i) {
    uvec4 w = texelFetch(verticesTexels, int(i));
    GpuVertex v;
    v.normal = w.x;
    v.tangent = w.y;
    v.uv = uintBitsToFloat(w.zw);
    return v;
}

#endif
