#include "render/scene_packing.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/packing.hpp>

#include "bvh/bvh_builder.h"
#include "common/check.h"
#include "render/octahedral.h"
#include "scene/material_lobes.h"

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
        // A second use of one image reads the first use's texels (Texture::texelsOf).
        const bool shared = t.texelsOf >= 0 && size_t(t.texelsOf) < out.textures.size();
        const uint32_t first = shared ? out.textures[size_t(t.texelsOf)].info.x : uint32_t(out.texels.size());
        g.info = glm::uvec4(first, t.width, t.height,
                            wrapCode(t.wrapS) | (wrapCode(t.wrapT) << 8) |
                                (t.nearest ? TEXTURE_NEAREST : 0u) | (t.secondUvSet ? TEXTURE_SECOND_UV_SET : 0u));
        const glm::mat3& m = t.uvTransform;  // column-major: m[column][row]
        g.uvRow0 = glm::vec4(m[0][0], m[1][0], m[2][0], 0);
        g.uvRow1 = glm::vec4(m[0][1], m[1][1], m[2][1], 0);
        const size_t n = shared ? 0 : size_t(t.width) * t.height;
        for (size_t i = 0; i < n; ++i) {
            const float* c = &t.rgba[4 * i];
            out.texels.emplace_back(glm::packHalf2x16({c[0], c[1]}), glm::packHalf2x16({c[2], c[3]}));
        }
        out.textures.push_back(g);
    }
}

// Corners with the same packed normal, tangent and uv share one GpuVertex: an open-addressing
// table of vertex indices keyed by the records' bytes. Positions are not part of the
// key (GpuTriangle keeps them), so even corners at different places merge. A corner
// of a material with a second uv set is two consecutive records (the second's uv is
// that set's: GpuVertex in shared/types.h), kept in a table of its own for pairs.
class VertexTable {
public:
    VertexTable(size_t corners, size_t recordsPerCorner) : m_records(recordsPerCorner) {
        size_t slots = 16;
        while (slots < 2 * corners) slots *= 2;
        m_slots.assign(slots, kEmpty);
    }
    // The index of the first of `m_records` records equal to `v`, appended when new.
    uint32_t add(const gpu::GpuVertex* v, std::vector<gpu::GpuVertex>& vertices) {
        static_assert(sizeof(gpu::GpuVertex) == 16);
        const size_t words = 4 * m_records;
        uint32_t w[8];
        std::memcpy(w, v, 4 * words);
        uint64_t h = 0x27d4eb2f165667c5ull;
        for (size_t i = 0; i < words; ++i) h = (h ^ w[i]) * 0x9e3779b97f4a7c15ull;
        h ^= h >> 29;
        const size_t mask = m_slots.size() - 1;
        for (size_t i = h & mask;; i = (i + 1) & mask) {
            const uint32_t s = m_slots[i];
            if (s == kEmpty) {
                m_slots[i] = uint32_t(vertices.size());
                vertices.insert(vertices.end(), v, v + m_records);
                return m_slots[i];
            }
            if (std::memcmp(&vertices[s], v, 4 * words) == 0) return s;
        }
    }

private:
    static constexpr uint32_t kEmpty = 0xffffffffu;
    size_t m_records;
    std::vector<uint32_t> m_slots;
};

}  // namespace

double deviceBytesPerTriangle(const PackedScene& p) {
    if (p.triangles.empty()) return 0;
    const size_t bytes = p.triangles.size() * sizeof(gpu::GpuTriangle) +
                         p.shading.size() * sizeof(gpu::GpuTriangleShading) +
                         p.vertices.size() * sizeof(gpu::GpuVertex) + p.nodes.size() * sizeof(gpu::GpuWideBvhNode);
    return double(bytes) / double(p.triangles.size());
}

PackedScene packScene(const Scene& scene, const Bvh& bvh) {
    PackedScene out;
    out.nodes = bvh.wide.nodes;
    const std::vector<bool> leafEnd = leafEnds(bvh);
    const size_t n = bvh.triangleOrder.size();
    out.triangles.resize(n);
    out.shading.resize(n);
    std::vector<bool> secondUvSet(scene.materials.size());
    for (size_t i = 0; i < scene.materials.size(); ++i) secondUvSet[i] = readsSecondUvSet(scene, scene.materials[i]);
    PF_CHECK(scene.uvs1.empty() || scene.uvs1.size() == scene.uvs.size());
    const bool anySecondUvSet = std::find(secondUvSet.begin(), secondUvSet.end(), true) != secondUvSet.end();
    VertexTable singles(3 * n, 1), pairs(anySecondUvSet ? 3 * n : 0, 2);
    for (size_t slot = 0; slot < n; ++slot) {
        const size_t t = bvh.triangleOrder[slot];
        const glm::vec3* p = &scene.positions[3 * t];
        const glm::vec3* nrm = &scene.normals[3 * t];
        const glm::vec2* uv = &scene.uvs[3 * t];
        // v0.w = 1 ends a BVH leaf (GpuTriangle, lib/bvh_traverse.glsl).
        out.triangles[slot] = {glm::vec4(p[0], leafEnd[slot] ? 1 : 0), glm::vec4(p[1], 0),
                               glm::vec4(p[2], 0)};
        out.surfaceArea += 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
        // The normal map's tangents (none: 0, and the shader never reads them).
        const bool tangents = !scene.tangents.empty() && glm::length(glm::vec3(scene.tangents[3 * t])) > 0.0f;
        uint32_t handedness = 0;  // bit k: corner k's bitangent is -cross(n, t)
        glm::uvec4 corners(0, 0, 0, 0);
        for (int v = 0; v < 3; ++v) {
            gpu::GpuVertex vertex{};
            vertex.normal = octahedralEncode(nrm[v]);
            vertex.tangent = tangents ? octahedralEncode(glm::vec3(scene.tangents[3 * t + v])) : 0u;
            vertex.uv = uv[v];
            if (secondUvSet[scene.materialIndex[t]]) {
                // (no primitive had the set: zero, as a missing TEXCOORD is)
                const glm::vec2 uv1 = scene.uvs1.empty() ? glm::vec2(0.0f) : scene.uvs1[3 * t + v];
                const gpu::GpuVertex pair[2] = {vertex, {0u, 0u, uv1}};
                corners[v] = pairs.add(pair, out.vertices);
            } else {
                corners[v] = singles.add(&vertex, out.vertices);
            }
            if (tangents && scene.tangents[3 * t + v].w < 0.0f) handedness |= 1u << v;
        }
        PF_CHECK(scene.materialIndex[t] < (1u << SHADING_HANDEDNESS_SHIFT));  // 29 bits
        corners.w = scene.materialIndex[t] | (handedness << SHADING_HANDEDNESS_SHIFT);
        out.shading[slot].meta = corners;
        // Caustic photons are aimed at what reflects or refracts them perfectly: the
        // mirror and glass lobes, by the rule the shader variant and the plan's caustic
        // map read (a smooth plastic's layer is a mirror; a full metal hides transmission).
        const MaterialLobes lobes = lobesOf(scene.materials[scene.materialIndex[t]]);
        if (lobes.mirror || lobes.glass)
            for (int v = 0; v < 3; ++v) out.specularBounds.extend(p[v]);
    }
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
                                (secondUvSet[i] ? MATERIAL_FLAG_SECOND_UV_SET : 0u) |
                                (m.emissiveTexture < 0 ? 0u : uint32_t(m.emissiveTexture + 1) << 16),
                            m.metallicRoughnessTexture < 0 ? NO_TEXTURE : uint32_t(m.metallicRoughnessTexture),
                            m.normalTexture < 0 ? NO_TEXTURE : uint32_t(m.normalTexture));
        auto texture = [](int t) { return t < 0 ? NO_TEXTURE : uint32_t(t); };
        g.textures = glm::uvec4(texture(m.transmissionTexture), texture(m.specularTexture),
                                texture(m.specularColorTexture), 0u);
        out.materials.push_back(g);
    }
    packTextures(scene, out);
    out.lights = buildLightTable(scene, bvh.triangleOrder);
    out.features = featuresOf(scene, out.lights);
    out.bounds = scene.bounds;
    if (!scene.bounds.empty()) out.sceneScale = std::max(1e-30f, 0.5f * glm::length(scene.bounds.extent()));
    return out;
}

}  // namespace pf
