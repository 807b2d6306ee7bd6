// The scene resident on the GPU: PackedScene's arrays in storage buffers, bound to
// the binding points of shaders/shared/bindings.h before every pass that reads them.
// The large per-triangle arrays are storage blocks or buffer textures as
// SceneBlockLayout chose (render/scene_layout.h); passes must be compiled with
// layout().defines().
#pragma once

#include "gl/buffer.h"
#include "gl/buffer_texture.h"
#include "render/scene_layout.h"
#include "render/scene_packing.h"

namespace pf {

class GpuScene {
public:
    GpuScene(const PackedScene& packed, const SceneBlockLayout& layout);
    // Split as this device's storage blocks require (scene_layout.h); passes that
    // read it must be compiled with layout().defines().
    explicit GpuScene(const PackedScene& packed);

    void bind() const;
    uint32_t triangleCount() const { return m_triangleCount; }
    uint32_t lightCount() const { return m_lightCount; }
    uint32_t nodeCount() const { return m_nodeCount; }
    const SceneBlockLayout& layout() const { return m_layout; }
    size_t bytes() const;

private:
    SceneBlockLayout m_layout;
    gl::Buffer m_triangles, m_shading, m_vertices, m_nodes, m_materials, m_lights, m_textures, m_texels;
    // Over m_triangles, m_nodes, m_shading, m_vertices where the layout says texels.
    gl::BufferTexture m_triangleTexels, m_nodeTexels, m_shadingTexels, m_vertexTexels;
    uint32_t m_triangleCount = 0, m_lightCount = 0, m_nodeCount = 0;
};

}  // namespace pf
