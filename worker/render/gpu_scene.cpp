#include "render/gpu_scene.h"

namespace pf {

GpuScene::GpuScene(const PackedScene& packed)
    : m_triangles(gl::Buffer::of(packed.triangles)),
      m_shading(gl::Buffer::of(packed.shading)),
      m_vertices(gl::Buffer::of(packed.vertices)),
      m_nodes(gl::Buffer::of(packed.nodes)),
      m_materials(gl::Buffer::of(packed.materials)),
      m_lights(gl::Buffer::of(packed.lights.lights)),
      m_portals(gl::Buffer::of(packed.lights.portals)),
      m_textures(gl::Buffer::of(packed.textures)),
      m_texels(gl::Buffer::of(packed.texels)),
      m_environment(gl::Buffer::of(packed.lights.environmentMap.texels)),
      m_environmentCdf(gl::Buffer::of(packed.lights.environmentMap.cdf)),
      m_triangleCount(static_cast<uint32_t>(packed.triangles.size())),
      m_lightCount(static_cast<uint32_t>(packed.lights.lights.size())),
      m_nodeCount(static_cast<uint32_t>(packed.nodes.size())) {
    m_triangleTexels = gl::BufferTexture(m_triangles);
    m_nodeTexels = gl::BufferTexture(m_nodes);
    m_shadingTexels = gl::BufferTexture(m_shading);
    m_vertexTexels = gl::BufferTexture(m_vertices);
    m_materialTexels = gl::BufferTexture(m_materials);
    m_lightTexels = gl::BufferTexture(m_lights);
    m_portalTexels = gl::BufferTexture(m_portals);
    m_textureTexels = gl::BufferTexture(m_textures);
    m_texelPool = gl::BufferTexture(m_texels, GL_RG32UI);
    m_environmentTexels = gl::BufferTexture(m_environment, GL_RGBA32F);
    m_environmentCdfTexels = gl::BufferTexture(m_environmentCdf, GL_R32F);
}

void GpuScene::bind() const {
    m_triangleTexels.bindUnit(TEXUNIT_TRIANGLES);
    m_shadingTexels.bindUnit(TEXUNIT_SHADING);
    m_vertexTexels.bindUnit(TEXUNIT_VERTICES);
    m_nodeTexels.bindUnit(TEXUNIT_BVH_NODES);
    m_materialTexels.bindUnit(TEXUNIT_MATERIALS);
    m_lightTexels.bindUnit(TEXUNIT_LIGHTS);
    m_portalTexels.bindUnit(TEXUNIT_LIGHT_PORTALS);
    m_textureTexels.bindUnit(TEXUNIT_TEXTURES);
    m_texelPool.bindUnit(TEXUNIT_TEXELS);
    m_environmentTexels.bindUnit(TEXUNIT_ENVIRONMENT);
    m_environmentCdfTexels.bindUnit(TEXUNIT_ENVIRONMENT_CDF);
}

size_t GpuScene::bytes() const {
    return m_triangles.size() + m_shading.size() + m_vertices.size() + m_nodes.size() + m_materials.size() +
           m_lights.size() + m_portals.size() + m_textures.size() + m_texels.size() + m_environment.size() +
           m_environmentCdf.size();
}

}  // namespace pf
