#include "render/scene_layout.h"

#include <algorithm>
#include <cstdlib>

#include "common/error.h"
#include "gl/buffer_texture.h"
#include "gl/gl.h"
#include "gl/gpu_types.h"
#include "render/scene_packing.h"

namespace pf {
namespace {

std::string mib(size_t bytes) {
    const double m = double(bytes) / double(1 << 20);
    char buf[32];
    std::snprintf(buf, sizeof buf, m < 10 ? "%.2f MiB" : "%.0f MiB", m);
    return buf;
}

size_t envCap(const char* name, size_t value, size_t least) {
    const char* cap = std::getenv(name);
    if (!cap) return value;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(cap, &end, 10);
    if (end == cap || *end != '\0' || v < least)
        throw SettingsError(std::string(name) + "=" + cap + ": expected a count of at least " + std::to_string(least));
    return std::min<size_t>(value, size_t(v));
}

}  // namespace

void checkArrayFitsTexels(const std::string& what, size_t count, size_t elementBytes, size_t maxTexels,
                          size_t texelBytes) {
    const size_t bytes = count * elementBytes;
    if (bytes / texelBytes <= maxTexels) return;
    throw SettingsError(what + " need " + mib(bytes) + " (" + std::to_string(count) +
                        " elements), more than one buffer texture (" + mib(maxTexels * texelBytes) +
                        ") of this device holds; simplify or decimate the scene's meshes, or use a GPU whose "
                        "limits are larger");
}

void checkSceneFitsTexels(const PackedScene& p, size_t maxTexels) {
    checkArrayFitsTexels("the triangle positions", p.triangles.size(), sizeof(gpu::GpuTriangle), maxTexels);
    checkArrayFitsTexels("the BVH nodes", p.nodes.size(), sizeof(gpu::GpuWideBvhNode), maxTexels);
    checkArrayFitsTexels("the triangles' vertex indices", p.shading.size(), sizeof(gpu::GpuTriangleShading),
                         maxTexels);
    checkArrayFitsTexels("the vertex normals and uvs", p.vertices.size(), sizeof(gpu::GpuVertex), maxTexels);
    checkArrayFitsTexels("the materials", p.materials.size(), sizeof(gpu::GpuMaterial), maxTexels);
    checkArrayFitsTexels("the lights", p.lights.lights.size(), sizeof(gpu::GpuLight), maxTexels);
    checkArrayFitsTexels("the light portals", p.lights.portals.size(), sizeof(gpu::GpuLightPortal), maxTexels);
    checkArrayFitsTexels("the textures", p.textures.size(), sizeof(gpu::GpuTexture), maxTexels);
    checkArrayFitsTexels("the textures' texels", p.texels.size(), 8, maxTexels, 8);
    checkArrayFitsTexels("the environment image's texels", p.lights.environmentMap.texels.size(), 16, maxTexels);
    checkArrayFitsTexels("the environment image's distribution", p.lights.environmentMap.cdf.size(), 4, maxTexels, 4);
}

size_t storageBlockBytes() {
    GLint64 limit = 0;
    glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &limit);
    size_t bytes = limit > 0 ? size_t(limit) : size_t(128) << 20;  // the GL 4.3 minimum
    bytes = envCap("PHOTONFARM_MAX_BLOCK_BYTES", bytes, 1024);
    return bytes;
}

size_t bufferTextureTexels() {
    return envCap("PHOTONFARM_MAX_TEXEL_BUFFER", gl::BufferTexture::maxTexels(), 1);
}

size_t storageOffsetAlignment() {
    GLint align = 0;
    glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &align);
    return align > 0 ? size_t(align) : 256;
}

}  // namespace pf
