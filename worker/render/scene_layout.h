// How the scene's arrays (triangles, BVH nodes, shading, vertices, materials, lights,
// texture records and the texel pool) live on the device: each one a buffer texture
// over its bytes (usamplerBuffer, RGBA32UI texels, the pool RG32UI;
// lib/scene_buffers.glsl), whatever its size. Why a buffer texture, and not a
// storage block, several blocks bound as ranges, or bindless handles:
//  - the traversal reads these arrays at addresses that differ from lane to lane, and
//    there a texel fetch is the fast path: on llvmpipe one gather where a storage load
//    is a loop over the lanes (2.5-4.3x faster traversal, bench/README.md "Scene arrays
//    as buffer textures"); on GPUs the read-only texture path, which GPU ray tracers
//    used for nodes (Aila and Laine 2009) and which shares the L1 with plain loads
//    since Volta (not measured on a GPU: none was lent);
//  - one storage block may hold only GL_MAX_SHADER_STORAGE_BLOCK_SIZE bytes (128 MiB
//    where OpenGL guarantees no more, as on llvmpipe); GL_MAX_TEXTURE_BUFFER_SIZE is
//    2^27 texels on llvmpipe and NVIDIA: one texture holds 2 GiB, 44 million
//    triangles' positions, with no chunk index to compute;
//  - a compute shader may have 16 storage blocks (llvmpipe, NVIDIA) and the shade pass
//    uses most of them; a buffer texture takes a texture unit (16 or more free);
//  - bindless (ARB_bindless_texture, NV_shader_buffer_load) is missing on llvmpipe and
//    most of Mesa, and we want one code path everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pf {

struct PackedScene;

// Throws SettingsError naming the array, its size and the limit when `count` elements
// of `elementBytes` (a multiple of `texelBytes`) are more than `maxTexels` texels.
void checkArrayFitsTexels(const std::string& what, size_t count, size_t elementBytes, size_t maxTexels,
                          size_t texelBytes = 16);

// The same for each of the scene's arrays.
void checkSceneFitsTexels(const PackedScene& packed, size_t maxTexels);

// The most bytes one storage block may hold: GL_MAX_SHADER_STORAGE_BLOCK_SIZE, or less
// where PHOTONFARM_MAX_BLOCK_BYTES says so (tests use it to exercise the image's bands
// on small images; it never raises the device's limit). Needs a GL context.
size_t storageBlockBytes();
// GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT. Needs a GL context.
size_t storageOffsetAlignment();
// GL_MAX_TEXTURE_BUFFER_SIZE, or less where PHOTONFARM_MAX_TEXEL_BUFFER says so. Needs
// a GL context.
size_t bufferTextureTexels();

}  // namespace pf
