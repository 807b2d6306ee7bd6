#include "render/gpu_scene.h"

#include <algorithm>

namespace pf {
namespace {

// Chunk 0 at `first`, chunk k > 0 at chunkBase + k - 1 (lib/scene_buffers.glsl).
void bindChunks(const gl::Buffer& buffer, const ChunkedArray& a, GLuint first, GLuint chunkBase) {
    if (a.chunks <= 1) {
        buffer.bindStorage(first);
        return;
    }
    for (uint32_t k = 0; k < a.chunks; ++k) {
        const size_t offset = size_t(k) * a.chunkBytes();
        const size_t size = std::min(a.chunkBytes(), a.bytes() - offset);
        buffer.bindStorageRange(k == 0 ? first : chunkBase + k - 1, offset, size);
    }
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
      m_nodeCount(static_cast<uint32_t>(packed.nodes.size())) {}

GpuScene::GpuScene(const PackedScene& packed)
    : GpuScene(packed, layoutSceneBlocks(packed, storageBlockBytes(), storageOffsetAlignment())) {}

void GpuScene::bind() const {
    bindChunks(m_triangles, m_layout.triangles, BINDING_TRIANGLES, BINDING_TRIANGLES_CHUNK);
    bindChunks(m_shading, m_layout.shading, BINDING_SHADING, BINDING_SHADING_CHUNK);
    bindChunks(m_vertices, m_layout.vertices, BINDING_VERTICES, BINDING_VERTICES_CHUNK);
    bindChunks(m_nodes, m_layout.nodes, BINDING_BVH_NODES, BINDING_BVH_NODES_CHUNK);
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
