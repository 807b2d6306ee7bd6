// Where the scene's large arrays (triangles, BVH nodes, shading, vertices) live on
// the device. One storage block may hold only GL_MAX_SHADER_STORAGE_BLOCK_SIZE bytes —
// 128 MiB where OpenGL guarantees no more (llvmpipe), 2 GiB and up on discrete GPUs —
// so an array larger than that is read as a buffer texture over the same buffer
// (usamplerBuffer, RGBA32UI texels), chosen at run time and compiled in as
// PF_<ARRAY>_TEXELS (lib/scene_buffers.glsl). Why a buffer texture, and not several
// storage blocks bound as ranges or bindless handles:
//  - a compute shader may have 16 storage blocks (llvmpipe, NVIDIA) and the shade
//    pass already uses most of them, so chunks as extra blocks do not fit where they
//    are needed; a buffer texture takes a texture unit (16 or more free) instead;
//  - GL_MAX_TEXTURE_BUFFER_SIZE is 2^27 texels on llvmpipe and NVIDIA: one texture
//    holds 2 GiB, 44 million triangles' positions, with no chunk index to compute;
//  - on GPUs, texture fetches go through the read-only texture cache, the path that
//    GPU ray tracers used for nodes before storage buffers (Aila and Laine 2009); a
//    scene that fits a block keeps the plain storage loads the traversal is tuned for;
//  - bindless (ARB_bindless_texture, NV_shader_buffer_load) is missing on llvmpipe and
//    most of Mesa, and we want one code path everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "gl/shader_library.h"

namespace pf {

struct PackedScene;

// One array's placement: a storage block, or a buffer texture when it is larger.
struct ArrayPlacement {
    std::string what;         // for messages: "the triangle positions"
    size_t count = 0;         // elements
    size_t elementBytes = 0;  // a multiple of 16 (one RGBA32UI texel)
    bool texels = false;      // read as a buffer texture
    size_t bytes() const { return count * elementBytes; }
};

// Where `count` elements of `elementBytes` go with blocks of `blockBytes` and buffer
// textures of at most `maxTexels`. Throws SettingsError naming the array, its size and
// the limits when neither holds it.
ArrayPlacement placeArray(std::string what, size_t count, size_t elementBytes, size_t blockBytes,
                          size_t maxTexels);

struct SceneBlockLayout {
    ArrayPlacement triangles, nodes, shading, vertices;
    // PF_<ARRAY>_TEXELS 1 for the arrays read as buffer textures.
    gl::Defines defines() const;
};

SceneBlockLayout layoutSceneBlocks(const PackedScene& packed, size_t blockBytes, size_t maxTexels);

// The most bytes one storage block may hold: GL_MAX_SHADER_STORAGE_BLOCK_SIZE, or less
// where PHOTONFARM_MAX_BLOCK_BYTES says so (tests use it to exercise the splits on
// small scenes and images; it never raises the device's limit). Needs a GL context.
size_t storageBlockBytes();
// GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT. Needs a GL context.
size_t storageOffsetAlignment();
// GL_MAX_TEXTURE_BUFFER_SIZE, or less where PHOTONFARM_MAX_TEXEL_BUFFER says so. Needs
// a GL context.
size_t bufferTextureTexels();

}  // namespace pf
