#include "render/scene_packing.h"

#include <cmath>

#include <glm/gtc/packing.hpp>

#include "bvh/bvh_builder.h"

namespace pf {
namespace {

uint32_t wrapCode(Texture::Wrap w) {
    switch (w) {
        case Texture::Wrap::kClamp: return WRAP_CLAMP;
        case Texture::Wrap::kMirror: return WRAP_MIRROR;
        case Texture::Wrap::kRepeat: return WRAP_REPEAT;
    }
    return WRAP_REPEAT;
}

void packTextures(const Scene& scene, PackedScene& out) {
    for (const Texture& t : scene.textures) {
        gpu::GpuTexture g{};
        g.info = glm::uvec4(static_cast<uint32_t>(out.texels.size()), t.width, t.height,
                            wrapCode(t.wrapS) | (wrapCode(t.wrapT) << 8) |
                                (t.nearest ? TEXTURE_NEAREST : 0u));
        const glm::mat3& m = t.uvTransform;  // column-major: m[column][row]
        g.uvRow0 = glm::vec4(m[0][0], m[1][0], m[2][0], 0);
        g.uvRow1 = glm::vec4(m[0][1], m[1][1], m[2][1], 0);
        const size_t n = size_t(t.width) * t.height;
        for (size_t i = 0; i < n; ++i) {
            const float* c = &t.rgba[4 * i];
            out.texels.emplace_back(glm::packHalf2x16({c[0], c[1]}), glm::packHalf2x16({c[2], c[3]}));
        }
        out.textures.push_back(g);
    }
}

// A unit vector as octahedral coordinates in two snorm16 (Cigolle et al. 2014), the
// bits of GpuTriangleShading's n.w: lib/surface.glsl's tangentOf decodes it.
float packedTangent(glm::vec3 t) {
    glm::vec2 p = glm::vec2(t.x, t.y) / (std::abs(t.x) + std::abs(t.y) + std::abs(t.z));
    if (t.z < 0.0f)
        p = (1.0f - glm::abs(glm::vec2(p.y, p.x))) * glm::vec2(p.x >= 0.0f ? 1.0f : -1.0f, p.y >= 0.0f ? 1.0f : -1.0f);
    return glm::uintBitsToFloat(glm::packSnorm2x16(p));
}

}  // namespace

gl::Defines SceneFeatures::defines() const {
    return {{"HAS_MIRROR", mirror ? "1" : "0"},
            {"HAS_GLASS", glass ? "1" : "0"},
            {"HAS_TEXTURES", textures ? "1" : "0"},
            {"HAS_LIGHTS", lights ? "1" : "0"},
            {"HAS_MICROFACET", microfacet ? "1" : "0"},
            {"HAS_VOLUME", volume ? "1" : "0"},
            {"HAS_NORMAL_MAP", normalMap ? "1" : "0"},
            {"HAS_ALPHA_MASK", alphaMask ? "1" : "0"},
            {"HAS_EMISSIVE_TEXTURE", emissiveTexture ? "1" : "0"}};
}

PackedScene packScene(const Scene& scene, const Bvh& bvh) {
    PackedScene out;
    out.nodes = bvh.wide.nodes;
    const std::vector<bool> leafEnd = leafEnds(bvh);
    const size_t n = bvh.triangleOrder.size();
    out.triangles.resize(n);
    out.shading.resize(n);
    for (size_t slot = 0; slot < n; ++slot) {
        const size_t t = bvh.triangleOrder[slot];
        const glm::vec3* p = &scene.positions[3 * t];
        const glm::vec3* nrm = &scene.normals[3 * t];
        const glm::vec2* uv = &scene.uvs[3 * t];
        // v0.w = 1 ends a BVH leaf (GpuTriangle, lib/bvh_traverse.glsl).
        out.triangles[slot] = {glm::vec4(p[0], leafEnd[slot] ? 1 : 0), glm::vec4(p[1], 0),
                               glm::vec4(p[2], 0)};
        out.surfaceArea += 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
        gpu::GpuTriangleShading& s = out.shading[slot];
        s.n0 = glm::vec4(nrm[0], 0);
        s.n1 = glm::vec4(nrm[1], 0);
        s.n2 = glm::vec4(nrm[2], 0);
        s.uv01 = glm::vec4(uv[0], uv[1]);
        s.uv2 = glm::vec4(uv[2], 0, 0);
        uint32_t handedness = 0;  // bit k: vertex k's bitangent is -cross(n, t)
        if (!scene.tangents.empty() && glm::length(glm::vec3(scene.tangents[3 * t])) > 0.0f) {
            const glm::vec4* tan = &scene.tangents[3 * t];
            s.n0.w = packedTangent(tan[0]);
            s.n1.w = packedTangent(tan[1]);
            s.n2.w = packedTangent(tan[2]);
            for (uint32_t v = 0; v < 3; ++v) handedness |= tan[v].w < 0.0f ? 1u << v : 0u;
        }
        s.meta = glm::uvec4(scene.materialIndex[t], scene.hasVertexNormals[t], handedness, 0);
        // Caustic photons are aimed at what reflects or refracts them perfectly.
        const Material& mat = scene.materials[scene.materialIndex[t]];
        if (mat.transmission > 0 || (mat.metallic > 0 && mat.maybeSmooth()))
            for (int v = 0; v < 3; ++v) out.specularBounds.extend(p[v]);
    }
    std::vector<bool> used(scene.materials.size(), false);
    for (uint32_t m : scene.materialIndex) used[m] = true;
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        gpu::GpuMaterial g{};
        g.baseColor = glm::vec4(m.baseColor, m.normalScale);
        g.emission = glm::vec4(m.emission, m.alphaCutoff);
        g.lobes = glm::vec4(m.metallic, m.transmission, m.ior, m.roughness);
        const float r = (m.ior - 1.0f) / (m.ior + 1.0f);
        g.volume = glm::vec4(m.attenuation, m.alpha);
        g.layer = glm::vec4(glm::min(glm::vec3(r * r) * m.specularColor, glm::vec3(1.0f)), m.specular);
        g.meta = glm::uvec4(m.baseColorTexture < 0 ? NO_TEXTURE : uint32_t(m.baseColorTexture),
                            (m.thinWalled ? MATERIAL_FLAG_THIN_WALLED : 0u) |
                                (m.doubleSided ? MATERIAL_FLAG_DOUBLE_SIDED : 0u) |
                                (m.alphaMode == Material::AlphaMode::kMask ? MATERIAL_FLAG_ALPHA_MASK : 0u) |
                                (m.alphaMode == Material::AlphaMode::kBlend ? MATERIAL_FLAG_ALPHA_BLEND : 0u) |
                                (m.emissiveTexture < 0 ? 0u : uint32_t(m.emissiveTexture + 1) << 16),
                            m.metallicRoughnessTexture < 0 ? NO_TEXTURE : uint32_t(m.metallicRoughnessTexture),
                            m.normalTexture < 0 ? NO_TEXTURE : uint32_t(m.normalTexture));
        out.materials.push_back(g);
        if (!used[i]) continue;
        // A perfect mirror: a smooth metal, or a smooth dielectric layer's reflection.
        const bool layer = m.metallic < 1 && m.transmission < 1 && m.specular > 0;
        out.features.mirror |= (m.metallic > 0 || layer) && m.maybeSmooth();
        out.features.glass |= m.metallic < 1 && m.transmission > 0;
        out.features.textures |= m.baseColorTexture >= 0 || m.metallicRoughnessTexture >= 0 ||
                                 m.normalTexture >= 0 || m.emissiveTexture >= 0;
        out.features.emissiveTexture |= m.emissiveTexture >= 0;
        out.features.normalMap |= m.normalTexture >= 0;
        out.features.alphaMask |= m.alphaTested();
        out.features.microfacet |= m.hasMicrofacet();
        out.features.volume |= !m.thinWalled && m.transmission > 0 && m.metallic < 1 &&
                               glm::any(glm::greaterThan(m.attenuation, glm::vec3(0.0f)));
    }
    packTextures(scene, out);
    out.lights = buildLightTable(scene, bvh.triangleOrder);
    out.features.lights = !out.lights.lights.empty();
    double punctualShare = 0;  // params.x: the light's share of the emitted power
    for (const gpu::GpuLight& l : out.lights.lights)
        if (l.meta.x != LIGHT_TRIANGLE) punctualShare += l.params.x;
    out.features.pointLit = punctualShare >= 0.5;
    out.bounds = scene.bounds;
    if (!scene.bounds.empty()) out.sceneScale = std::max(1e-30f, 0.5f * glm::length(scene.bounds.extent()));
    return out;
}

}  // namespace pf
