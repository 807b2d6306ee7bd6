// The scene laid out in the GPU structs, in BVH leaf order: what GpuScene uploads.
// Pure CPU, so tests can check it without a context.
#pragma once

#include <vector>

#include "bvh/bvh.h"
#include "gl/gpu_types.h"
#include "gl/shader_library.h"
#include "render/light_table.h"
#include "render/scene_features.h"
#include "scene/scene.h"

namespace pf {

struct PackedScene {
    std::vector<gpu::GpuTriangle> triangles;
    std::vector<gpu::GpuTriangleShading> shading;  // corner vertex indices, material
    std::vector<gpu::GpuVertex> vertices;          // distinct (normal, tangent, uv[, uv1]) corners
    std::vector<gpu::GpuWideBvhNode> nodes;  // the wide BVH (Bvh::wide), what the GPU traverses
    std::vector<gpu::GpuMaterial> materials;
    LightTable lights;
    std::vector<gpu::GpuTexture> textures;
    std::vector<glm::uvec2> texels;  // linear RGBA as two packHalf2x16 words
    SceneFeatures features;  // featuresOf(scene, lights)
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
