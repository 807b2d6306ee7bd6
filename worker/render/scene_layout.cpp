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

void addDefines(gl::Defines& out, const ArrayPlacement& a, const char* key) {
    if (a.texels) out.emplace_back(std::string("PF_") + key + "_TEXELS", "1");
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

ArrayPlacement placeArray(std::string what, size_t count, size_t elementBytes, size_t blockBytes,
                          size_t maxTexels) {
    ArrayPlacement a;
    a.what = std::move(what);
    a.count = count;
    a.elementBytes = elementBytes;
    if (a.bytes() <= blockBytes) return a;
    a.texels = true;
    const size_t texels = a.bytes() / 16;
    if (texels > maxTexels)
        throw SettingsError(a.what + " need " + mib(a.bytes()) + " (" + std::to_string(count) +
                            " elements), more than one storage block (" + mib(blockBytes) +
                            ") or one buffer texture (" + mib(maxTexels * 16) +
                            ") of this device holds; simplify or decimate the scene's meshes, or use a GPU whose "
                            "limits are larger");
    return a;
}

gl::Defines SceneBlockLayout::defines() const {
    gl::Defines d;
    addDefines(d, triangles, "TRIANGLE");
    addDefines(d, nodes, "BVH_NODE");
    addDefines(d, shading, "SHADING");
    addDefines(d, vertices, "VERTEX");
    return d;
}

SceneBlockLayout layoutSceneBlocks(const PackedScene& p, size_t blockBytes, size_t maxTexels) {
    SceneBlockLayout l;
    l.triangles = placeArray("the triangle positions", p.triangles.size(), sizeof(gpu::GpuTriangle), blockBytes,
                             maxTexels);
    l.nodes = placeArray("the BVH nodes", p.nodes.size(), sizeof(gpu::GpuWideBvhNode), blockBytes, maxTexels);
    l.shading = placeArray("the triangles' vertex indices", p.shading.size(), sizeof(gpu::GpuTriangleShading),
                           blockBytes, maxTexels);
    l.vertices = placeArray("the vertex normals and uvs", p.vertices.size(), sizeof(gpu::GpuVertex), blockBytes,
                            maxTexels);
    return l;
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
