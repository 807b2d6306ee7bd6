#include "render/gpu_scene.h"

namespace pf {
namespace {

void bindArray(const gl::Buffer& buffer, const gl::BufferTexture& texels, GLuint binding, GLuint unit) {
    if (texels) texels.bindUnit(unit);
    else buffer.bindStorage(binding);
}

}  // namespace

GpuScene::GpuScene(const PackedScene& packed, const SceneBlockLayout& layout)
    : m_layout(layout),
      m_triangles(gl::Buffer::of(packed.triangles)),
      m_shading(gl::Buffer::of(packed.shading)),
      m_vertices(gl::Buffer::of(packed.vertices)),
      m_nodes(gl::Buffer::of(packed.nodes)),
      m_materials(gl::Buffer::of(packed.materials)),
      m_lights(gl::Buffer::of(packed.lights.lights)),
      m_textures(gl::Buffer::of(packed.textures)),
      m_texels(gl::Buffer::of(packed.texels)),
      m_triangleCount(static_cast<uint32_t>(packed.triangles.size())),
      m_lightCount(static_cast<uint32_t>(packed.lights.lights.size())),
      m_nodeCount(static_cast<uint32_t>(packed.nodes.size())) {
    if (layout.triangles.texels) m_triangleTexels = gl::BufferTexture(m_triangles);
    if (layout.nodes.texels) m_nodeTexels = gl::BufferTexture(m_nodes);
    if (layout.shading.texels) m_shadingTexels = gl::BufferTexture(m_shading);
    if (layout.vertices.texels) m_vertexTexels = gl::BufferTexture(m_vertices);
}

GpuScene::GpuScene(const PackedScene& packed)
    : GpuScene(packed, layoutSceneBlocks(packed, storageBlockBytes(), bufferTextureTexels())) {}

void GpuScene::bind() const {
    bindArray(m_triangles, m_triangleTexels, BINDING_TRIANGLES, TEXUNIT_TRIANGLES);
    bindArray(m_shading, m_shadingTexels, BINDING_SHADING, TEXUNIT_SHADING);
    bindArray(m_vertices, m_vertexTexels, BINDING_VERTICES, TEXUNIT_VERTICES);
    bindArray(m_nodes, m_nodeTexels, BINDING_BVH_NODES, TEXUNIT_BVH_NODES);
    m_materials.bindStorage(BINDING_MATERIALS);
    m_lights.bindStorage(BINDING_LIGHTS);
    m_textures.bindStorage(BINDING_TEXTURES);
    m_texels.bindStorage(BINDING_TEXELS);
}

size_t GpuScene::bytes() const {
    return m_triangles.size() + m_shading.size() + m_vertices.size() + m_nodes.size() + m_materials.size() +
           m_lights.size() + m_textures.size() + m_texels.size();
}

}  // namespace pf
