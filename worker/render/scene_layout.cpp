#include "render/scene_layout.h"

#include <algorithm>
#include <cstdlib>

#include "common/error.h"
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

void addDefines(gl::Defines& out, const ChunkedArray& a, const char* key) {
    if (a.chunks <= 1) return;
    out.emplace_back(std::string("PF_") + key + "_CHUNKS", std::to_string(a.chunks));
    out.emplace_back(std::string("PF_") + key + "_CHUNK_SHIFT", std::to_string(a.shift));
}

}  // namespace

ChunkedArray chunkArray(std::string what, size_t count, size_t elementBytes, size_t blockBytes,
                        size_t offsetAlignment) {
    ChunkedArray a;
    a.what = std::move(what);
    a.count = count;
    a.elementBytes = elementBytes;
    if (a.bytes() <= blockBytes) return a;  // one block: chunks 1, no split
    uint32_t shift = 0;
    while (shift < 30 && (size_t(2) << shift) * elementBytes <= blockBytes) ++shift;
    if ((size_t(1) << shift) * elementBytes % std::max<size_t>(offsetAlignment, 1) != 0)
        throw SettingsError("the storage-block limit of " + std::to_string(blockBytes) + " bytes is too small to split " +
                            a.what + " at offsets aligned to " + std::to_string(offsetAlignment) + " bytes");
    a.shift = shift;
    const size_t per = size_t(1) << shift;
    a.chunks = uint32_t((count + per - 1) / per);
    if (a.chunks > PF_MAX_SCENE_CHUNKS)
        throw SettingsError(a.what + " need " + mib(a.bytes()) + ", more than " + std::to_string(PF_MAX_SCENE_CHUNKS) +
                            " storage blocks of " + mib(a.chunkBytes()) + " hold (" +
                            mib(size_t(PF_MAX_SCENE_CHUNKS) * a.chunkBytes()) + ", " +
                            std::to_string(size_t(PF_MAX_SCENE_CHUNKS) * per) + " elements for " +
                            std::to_string(count) +
                            "); simplify or split the scene's meshes, or use a GPU with larger storage blocks");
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

SceneBlockLayout layoutSceneBlocks(const PackedScene& p, size_t blockBytes, size_t offsetAlignment) {
    SceneBlockLayout l;
    l.triangles = chunkArray("the triangle positions", p.triangles.size(), sizeof(gpu::GpuTriangle), blockBytes,
                             offsetAlignment);
    l.nodes = chunkArray("the BVH nodes", p.nodes.size(), sizeof(gpu::GpuWideBvhNode), blockBytes, offsetAlignment);
    l.shading = chunkArray("the triangles' vertex indices", p.shading.size(), sizeof(gpu::GpuTriangleShading),
                           blockBytes, offsetAlignment);
    l.vertices = chunkArray("the vertex normals and uvs", p.vertices.size(), sizeof(gpu::GpuVertex), blockBytes,
                            offsetAlignment);
    return l;
}

size_t storageBlockBytes() {
    GLint64 limit = 0;
    glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &limit);
    size_t bytes = limit > 0 ? size_t(limit) : size_t(128) << 20;  // the GL 4.3 minimum
    if (const char* cap = std::getenv("PHOTONFARM_MAX_BLOCK_BYTES")) {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(cap, &end, 10);
        if (end == cap || *end != '\0' || v < 1024)
            throw SettingsError(std::string("PHOTONFARM_MAX_BLOCK_BYTES=") + cap +
                                ": expected a byte count of at least 1024");
        bytes = std::min<size_t>(bytes, size_t(v));
    }
    return bytes;
}

size_t storageOffsetAlignment() {
    GLint align = 0;
    glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &align);
    return align > 0 ? size_t(align) : 256;
}

}  // namespace pf
