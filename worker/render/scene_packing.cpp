#include "render/scene_packing.h"

#include <cstring>

#include <glm/gtc/packing.hpp>

#include "bvh/bvh_builder.h"
#include "render/octahedral.h"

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
        const size_t n = size_t(t.width) * t.height;
        for (size_t i = 0; i < n; ++i) {
            const float* c = &t.rgba[4 * i];
            out.texels.emplace_back(glm::packHalf2x16({c[0], c[1]}), glm::packHalf2x16({c[2], c[3]}));
        }
        out.textures.push_back(g);
    }
}

// Corners with the same packed normal and uv share one GpuVertex: an open-addressing
// table of vertex indices keyed by the vertex's 12 meaningful bytes. Positions are not
// part of the key (GpuTriangle keeps them), so even corners at different places merge.
class VertexTable {
public:
    explicit VertexTable(size_t corners) {
        size_t slots = 16;
        while (slots < 2 * corners) slots *= 2;
        m_slots.assign(slots, kEmpty);
    }
    uint32_t add(const gpu::GpuVertex& v, std::vector<gpu::GpuVertex>& vertices) {
        uint32_t ux, uy;
        std::memcpy(&ux, &v.uv.x, 4);
        std::memcpy(&uy, &v.uv.y, 4);
        uint64_t h = (uint64_t(v.normal) * 0x9e3779b97f4a7c15ull) ^ (uint64_t(ux) * 0xc2b2ae3d27d4eb4full) ^
                     (uint64_t(uy) * 0x165667b19e3779f9ull);
        h ^= h >> 29;
        const size_t mask = m_slots.size() - 1;
        for (size_t i = h & mask;; i = (i + 1) & mask) {
            const uint32_t s = m_slots[i];
            if (s == kEmpty) {
                m_slots[i] = uint32_t(vertices.size());
                vertices.push_back(v);
                return m_slots[i];
            }
            const gpu::GpuVertex& o = vertices[s];
            if (o.normal == v.normal && std::memcmp(&o.uv, &v.uv, sizeof(v.uv)) == 0) return s;
        }
    }

private:
    static constexpr uint32_t kEmpty = 0xffffffffu;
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

gl::Defines SceneFeatures::defines() const {
    return {{"HAS_MIRROR", mirror ? "1" : "0"},
            {"HAS_GLASS", glass ? "1" : "0"},
            {"HAS_TEXTURES", textures ? "1" : "0"},
            {"HAS_LIGHTS", lights ? "1" : "0"}};
}

PackedScene packScene(const Scene& scene, const Bvh& bvh) {
    PackedScene out;
    out.nodes = bvh.wide.nodes;
    const std::vector<bool> leafEnd = leafEnds(bvh);
    const size_t n = bvh.triangleOrder.size();
    out.triangles.resize(n);
    out.shading.resize(n);
    VertexTable table(3 * n);
    for (size_t slot = 0; slot < n; ++slot) {
        const size_t t = bvh.triangleOrder[slot];
        const glm::vec3* p = &scene.positions[3 * t];
        const glm::vec3* nrm = &scene.normals[3 * t];
        const glm::vec2* uv = &scene.uvs[3 * t];
        // v0.w = 1 ends a BVH leaf (GpuTriangle, lib/bvh_traverse.glsl).
        out.triangles[slot] = {glm::vec4(p[0], leafEnd[slot] ? 1 : 0), glm::vec4(p[1], 0),
                               glm::vec4(p[2], 0)};
        out.surfaceArea += 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
        glm::uvec4 corners(0, 0, 0, scene.materialIndex[t]);
        for (int v = 0; v < 3; ++v) {
            gpu::GpuVertex vertex{};
            vertex.normal = octahedralEncode(nrm[v]);
            vertex.tangent = 0;
            vertex.uv = uv[v];
            corners[v] = table.add(vertex, out.vertices);
        }
        out.shading[slot].meta = corners;
        if (scene.materials[scene.materialIndex[t]].hasSpecular())
            for (int v = 0; v < 3; ++v) out.specularBounds.extend(p[v]);
    }
    std::vector<bool> used(scene.materials.size(), false);
    for (uint32_t m : scene.materialIndex) used[m] = true;
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        gpu::GpuMaterial g{};
        g.baseColor = glm::vec4(m.baseColor, 1);
        g.emission = glm::vec4(m.emission, 0);
        g.lobes = glm::vec4(m.metallic, m.transmission, m.ior, 0);
        g.meta = glm::uvec4(m.baseColorTexture < 0 ? NO_TEXTURE : uint32_t(m.baseColorTexture),
                            (m.thinWalled ? MATERIAL_FLAG_THIN_WALLED : 0u) |
                                (m.doubleSided ? MATERIAL_FLAG_DOUBLE_SIDED : 0u),
                            0, 0);
        out.materials.push_back(g);
        if (!used[i]) continue;
        out.features.mirror |= m.metallic > 0;
        out.features.glass |= m.metallic < 1 && m.transmission > 0;
        out.features.textures |= m.baseColorTexture >= 0;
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
