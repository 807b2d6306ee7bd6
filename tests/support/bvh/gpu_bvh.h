// A mesh's BVH and triangles on the GPU, bound to the texture units the renderer binds
// them to (lib/scene_buffers.glsl, render/gpu_scene.cpp), for the test shaders that
// trace rays (tests/gpu/bvh, tests/gpu/photons/gather_walls_test.cpp).
#pragma once

#include <vector>

#include "bvh/bvh_builder.h"
#include "gl/buffer.h"
#include "gl/buffer_texture.h"
#include "shared/bindings.h"
#include "support/bvh/test_meshes.h"

namespace pf::test {

struct BoundBvh {
    // Uploads `mesh` with `bvh` (built from it) and binds both; the GL context must exist.
    BoundBvh(const Positions& mesh, const Bvh& bvh)
        : triangles(reorderTriangles(mesh, bvh)), triangleBuffer(gl::Buffer::of(triangles)),
          nodeBuffer(gl::Buffer::of(bvh.wide.nodes)), triangleTexels(triangleBuffer), nodeTexels(nodeBuffer) {
        triangleTexels.bindUnit(TEXUNIT_TRIANGLES);
        nodeTexels.bindUnit(TEXUNIT_BVH_NODES);
    }
    std::vector<gpu::GpuTriangle> triangles;  // leaf order: GpuHit.triangle indexes it
    gl::Buffer triangleBuffer, nodeBuffer;
    gl::BufferTexture triangleTexels, nodeTexels;
};

}  // namespace pf::test
