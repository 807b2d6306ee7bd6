// How the scene's large arrays (triangles, BVH nodes, shading, vertices) are laid into
// storage blocks. One storage block may hold only GL_MAX_SHADER_STORAGE_BLOCK_SIZE
// bytes — 128 MiB where OpenGL guarantees no more (llvmpipe), 2 GiB and up on discrete
// GPUs — so an array larger than that is one buffer object bound as several ranges
// ("chunks") of 2^shift elements at consecutive binding points (shared/bindings.h),
// and lib/scene_buffers.glsl picks the chunk from the index's high bits. The chunk
// counts and shifts become #defines, so a scene that fits one block compiles to plain
// array reads. Why storage blocks and not texture buffers or bindless handles:
//  - the traversal is tuned for storage loads: a 64-byte node is one request, where a
//    texture buffer fetches 16-byte texels through the texture unit (four fetches a
//    node, format conversion), and GL_MAX_TEXTURE_BUFFER_SIZE is a limit of its own
//    (2^27 texels on NVIDIA, 65536 guaranteed);
//  - on GPUs the block limit is large, so the split costs them nothing; it is there
//    for devices at the guaranteed minimum, where it costs a switch per fetch;
//  - bindless (ARB_bindless_texture, NV_shader_buffer_load) is missing on llvmpipe
//    and Mesa's other drivers, and we want one code path everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "gl/shader_library.h"

namespace pf {

struct PackedScene;

// One array's split: `chunks` ranges of 2^shift elements (the last one shorter).
struct ChunkedArray {
    std::string what;         // for messages: "the triangle positions"
    size_t count = 0;         // elements
    size_t elementBytes = 0;
    uint32_t chunks = 1;
    uint32_t shift = 31;
    size_t bytes() const { return count * elementBytes; }
    size_t chunkBytes() const { return (size_t(1) << shift) * elementBytes; }
};

// The split of `count` elements of `elementBytes` into blocks of at most `blockBytes`
// (and offsets that are multiples of `offsetAlignment`). Throws SettingsError naming
// the array and the numbers when it needs more than PF_MAX_SCENE_CHUNKS blocks.
ChunkedArray chunkArray(std::string what, size_t count, size_t elementBytes, size_t blockBytes,
                        size_t offsetAlignment);

struct SceneBlockLayout {
    ChunkedArray triangles, nodes, shading, vertices;
    // PF_<ARRAY>_CHUNKS / _CHUNK_SHIFT for the arrays split in more than one block.
    gl::Defines defines() const;
};

SceneBlockLayout layoutSceneBlocks(const PackedScene& packed, size_t blockBytes, size_t offsetAlignment);

// The most bytes one storage block may hold: GL_MAX_SHADER_STORAGE_BLOCK_SIZE, or less
// where PHOTONFARM_MAX_BLOCK_BYTES says so (tests use it to exercise the splits on
// small scenes and images; it never raises the device's limit). Needs a GL context.
size_t storageBlockBytes();
// GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT. Needs a GL context.
size_t storageOffsetAlignment();

}  // namespace pf
