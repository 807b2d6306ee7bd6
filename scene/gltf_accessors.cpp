#include "scene/gltf_accessors.h"

#include <algorithm>
#include <cstring>
#include <initializer_list>

#include "common/error.h"

namespace pf::gltf {
namespace {

// One accessor's elements, all inside their buffer: element i starts at
// data + i * stride and has elementSize bytes.
struct ElementSpan {
    const uint8_t* data = nullptr;
    size_t count = 0;
    size_t stride = 0;
    int componentType = 0;
};

std::string describe(int index, const std::string& role) {
    return "accessor " + std::to_string(index) + " (" + role + ")";
}

[[noreturn]] void fail(int index, const std::string& role, const std::string& why) {
    throw SceneError("GltfLoader::readAccessor(): " + describe(index, role) + ": " + why);
}

const tinygltf::Accessor& accessorAt(const Context& ctx, int index,
                                     const std::string& role) {
    if (index < 0 || size_t(index) >= ctx.model.accessors.size()) {
        fail(index, role,
             "index out of range (the file has " +
                 std::to_string(ctx.model.accessors.size()) + " accessors)");
    }
    return ctx.model.accessors[size_t(index)];
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        default:
            return "a matrix or unknown type";
    }
}

// Checks the accessor against the expected type and component types, and its byte
// range against its bufferView and buffer.
ElementSpan spanOf(const Context& ctx, int index, const std::string& role, int type,
                   std::initializer_list<int> componentTypes,
                   bool requireNormalizedInts) {
    const tinygltf::Accessor& a = accessorAt(ctx, index, role);
    if (a.sparse.isSparse) fail(index, role, "sparse accessors are not supported");
    if (a.type != type) {
        fail(index, role,
             std::string("type is ") + typeName(a.type) + ", expected " + typeName(type));
    }
    bool typeOk = false;
    for (int t : componentTypes) typeOk = typeOk || a.componentType == t;
    if (!typeOk)
        fail(index, role, "unsupported componentType " + std::to_string(a.componentType));
    const bool isInt = a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (requireNormalizedInts && isInt && !a.normalized)
        fail(index, role, "integer components must be normalized");

    if (a.bufferView < 0 || size_t(a.bufferView) >= ctx.model.bufferViews.size()) {
        fail(index, role,
             "bufferView " + std::to_string(a.bufferView) + " out of range (" +
                 std::to_string(ctx.model.bufferViews.size()) + " bufferViews)");
    }
    const tinygltf::BufferView& view = ctx.model.bufferViews[size_t(a.bufferView)];
    if (view.buffer < 0 || size_t(view.buffer) >= ctx.model.buffers.size()) {
        fail(index, role,
             "bufferView " + std::to_string(a.bufferView) + " names buffer " +
                 std::to_string(view.buffer) + ", out of range (" +
                 std::to_string(ctx.model.buffers.size()) + " buffers)");
    }
    const std::vector<unsigned char>& buffer =
        ctx.model.buffers[size_t(view.buffer)].data;
    if (view.byteOffset > buffer.size() ||
        view.byteLength > buffer.size() - view.byteOffset) {
        fail(index, role,
             "bufferView " + std::to_string(a.bufferView) + " (bytes " +
                 std::to_string(view.byteOffset) + " + " +
                 std::to_string(view.byteLength) + ") exceeds buffer " +
                 std::to_string(view.buffer) + " of " + std::to_string(buffer.size()) +
                 " bytes");
    }
    const size_t elementSize =
        size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))) *
        size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
    const size_t stride = view.byteStride ? view.byteStride : elementSize;
    if (stride < elementSize) {
        fail(index, role,
             "byteStride " + std::to_string(stride) + " is smaller than the element (" +
                 std::to_string(elementSize) + " bytes)");
    }
    ElementSpan span{nullptr, a.count, stride, a.componentType};
    if (a.count == 0) return span;
    const size_t available =
        a.byteOffset <= view.byteLength ? view.byteLength - a.byteOffset : 0;
    if (available < elementSize || (a.count - 1) > (available - elementSize) / stride) {
        fail(index, role,
             std::to_string(a.count) + " elements of " + std::to_string(elementSize) +
                 " bytes, stride " + std::to_string(stride) + ", from offset " +
                 std::to_string(a.byteOffset) + " exceed bufferView " +
                 std::to_string(a.bufferView) + " of " + std::to_string(view.byteLength) +
                 " bytes");
    }
    span.data = buffer.data() + view.byteOffset + a.byteOffset;
    return span;
}

template <typename T>
T load(const uint8_t* p) {
    T value;
    std::memcpy(&value, p, sizeof(T));  // glTF data is little-endian, like our targets
    return value;
}

float loadNormalized(const uint8_t* p, int componentType) {
    if (componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return float(*p) / 255.0f;
    if (componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
        return float(load<uint16_t>(p)) / 65535.0f;
    return load<float>(p);
}

// glTF's normalized integers, signed ones clamped at -1 (Appendix: "Animations").
double loadComponent(const uint8_t* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return std::max(double(load<int8_t>(p)) / 127.0, -1.0);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return double(*p) / 255.0;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return std::max(double(load<int16_t>(p)) / 32767.0, -1.0);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return double(load<uint16_t>(p)) / 65535.0;
        default:
            return double(load<float>(p));
    }
}

}  // namespace

std::vector<double> readComponents(const Context& ctx, int index, const std::string& role, int type,
                                   std::initializer_list<int> componentTypes) {
    ElementSpan s = spanOf(ctx, index, role, type, componentTypes, true);
    const size_t components = size_t(tinygltf::GetNumComponentsInType(uint32_t(type)));
    const size_t componentSize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(s.componentType)));
    std::vector<double> out(s.count * components);
    for (size_t i = 0; i < s.count; ++i) {
        const uint8_t* p = s.data + i * s.stride;
        for (size_t c = 0; c < components; ++c)
            out[i * components + c] = loadComponent(p + c * componentSize, s.componentType);
    }
    return out;
}

size_t accessorCount(const Context& ctx, int index, const std::string& role) {
    return accessorAt(ctx, index, role).count;
}

std::vector<glm::vec3> readVec3(const Context& ctx, int index, const std::string& role) {
    ElementSpan s = spanOf(ctx, index, role, TINYGLTF_TYPE_VEC3,
                           {TINYGLTF_COMPONENT_TYPE_FLOAT}, false);
    std::vector<glm::vec3> out(s.count);
    for (size_t i = 0; i < s.count; ++i)
        std::memcpy(&out[i], s.data + i * s.stride, sizeof(glm::vec3));
    return out;
}

std::vector<glm::vec2> readTexCoords(const Context& ctx, int index,
                                     const std::string& role) {
    ElementSpan s =
        spanOf(ctx, index, role, TINYGLTF_TYPE_VEC2,
               {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
               true);
    const size_t componentSize =
        size_t(tinygltf::GetComponentSizeInBytes(uint32_t(s.componentType)));
    std::vector<glm::vec2> out(s.count);
    for (size_t i = 0; i < s.count; ++i) {
        const uint8_t* p = s.data + i * s.stride;
        out[i] = {loadNormalized(p, s.componentType),
                  loadNormalized(p + componentSize, s.componentType)};
    }
    return out;
}

std::vector<uint32_t> readIndices(const Context& ctx, int index, const std::string& role,
                                  size_t vertexCount) {
    ElementSpan s = spanOf(
        ctx, index, role, TINYGLTF_TYPE_SCALAR,
        {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
         TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
        false);
    std::vector<uint32_t> out(s.count);
    for (size_t i = 0; i < s.count; ++i) {
        const uint8_t* p = s.data + i * s.stride;
        uint32_t v = s.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? *p
                     : s.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                         ? load<uint16_t>(p)
                         : load<uint32_t>(p);
        if (v >= vertexCount) {
            fail(index, role,
                 "index value " + std::to_string(v) + " at element " + std::to_string(i) +
                     " is >= the vertex count " + std::to_string(vertexCount));
        }
        out[i] = v;
    }
    return out;
}

}  // namespace pf::gltf
