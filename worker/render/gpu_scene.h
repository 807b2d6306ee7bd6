// The scene resident on the GPU: PackedScene's arrays in buffers, each read as a
// buffer texture (render/scene_layout.h says why) bound to its texture unit of
// shaders/shared/bindings.h before every pass that reads it.
#pragma once

#include "gl/buffer.h"
#include "gl/buffer_texture.h"
#include "render/scene_layout.h"
#include "render/scene_packing.h"

namespace pf {

class GpuScene {
public:
    // The arrays must fit buffer textures (checkSceneFitsTexels, which the renderer
    // calls before anything is uploaded).
    explicit GpuScene(const PackedScene& packed);

    void bind() const;
    uint32_t triangleCount() const { return m_triangleCount; }
    uint32_t lightCount() const { return m_lightCount; }
    uint32_t nodeCount() const { return m_nodeCount; }
    size_t bytes() const;

private:
    gl::Buffer m_triangles, m_shading, m_vertices, m_nodes, m_materials, m_lights, m_portals, m_textures, m_texels;
    gl::Buffer m_environment, m_environmentCdf;  // the environment image's texels and cdfs
    // Over the buffers of the same names.
    gl::BufferTexture m_triangleTexels, m_nodeTexels, m_shadingTexels, m_vertexTexels, m_materialTexels,
        m_lightTexels, m_portalTexels, m_textureTexels, m_texelPool, m_environmentTexels, m_environmentCdfTexels;
    uint32_t m_triangleCount = 0, m_lightCount = 0, m_nodeCount = 0;
};

}  // namespace pf
