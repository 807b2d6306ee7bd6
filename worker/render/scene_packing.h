// The scene laid out in the GPU structs, in BVH leaf order: what GpuScene uploads.
// Pure CPU, so tests can check it without a context.
#pragma once

#include <vector>

#include "bvh/bvh.h"
#include "gl/gpu_types.h"
#include "gl/shader_library.h"
#include "render/light_table.h"
#include "scene/scene.h"

namespace pf {

// What the scene uses; shader variants are compiled with only these features.
struct SceneFeatures {
    bool mirror = false;
    bool glass = false;
    bool textures = false;
    bool lights = false;
    // A GGX lobe or a dielectric specular layer (Material::hasMicrofacet): the BRDF of
    // lib/gltf_brdf.glsl, glossy photon estimates and MIS direct light are compiled.
    bool microfacet = false;
    // A solid glass with KHR_materials_volume attenuation (Beer-Lambert inside it).
    bool volume = false;
    // A material with a normalTexture: shading normals perturbed in the tangent frame.
    bool normalMap = false;
    // A material with alphaMode MASK or BLEND: every ray's traversal tests alpha.
    bool alphaMask = false;
    // An emitter with an emissiveTexture: light samples and photons read the texel.
    bool emissiveTexture = false;
    // A material whose textures read two uv sets: corners carry the second (GpuVertex).
    bool secondUvSet = false;
    // Punctual lights (point, spot, directional) emit at least half the power: caustics
    // as sharp as the optics make them, where an area light's extent blurs them.
    bool pointLit = false;
    // Punctual or directional lights: their photons can be emitted by an emission guide
    // (photons/emission_guide.h).
    bool guidedLights = false;
    bool directionalLights = false;  // of those, directional ones (guided by default)
    gl::Defines defines() const;
};

struct PackedScene {
    std::vector<gpu::GpuTriangle> triangles;
    std::vector<gpu::GpuTriangleShading> shading;  // corner vertex indices, material
    std::vector<gpu::GpuVertex> vertices;          // distinct (normal, tangent, uv[, uv1]) corners
    std::vector<gpu::GpuWideBvhNode> nodes;  // the wide BVH (Bvh::wide), what the GPU traverses
    std::vector<gpu::GpuMaterial> materials;
    LightTable lights;
    std::vector<gpu::GpuTexture> textures;
    std::vector<glm::uvec2> texels;  // linear RGBA as two packHalf2x16 words
    SceneFeatures features;
    float sceneScale = 1.0f;  // bounding radius: the disk directional photons start from
    Bounds bounds;
    Bounds specularBounds;    // of the mirror and glass triangles: where caustic photons aim
    double surfaceArea = 0;   // of all triangles; sets photon density and grid cells
};

PackedScene packScene(const Scene& scene, const Bvh& bvh);

// Device bytes of the scene's per-triangle arrays (triangles, shading, vertices, BVH
// nodes) per triangle: what `photonfarm info` reports; 0 without triangles.
double deviceBytesPerTriangle(const PackedScene& packed);

}  // namespace pf
