// A GL buffer object (immutable storage, DSA), move-only. Storage buffers, uniform
// blocks and indirect-dispatch arguments all use it.
#pragma once

#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

#include "gl/gl.h"

namespace pf::gl {

class Buffer {
public:
    Buffer() = default;
    // `bytes` may be 0: a 16-byte buffer is made so that it can still be bound.
    explicit Buffer(size_t bytes, const void* data = nullptr);
    template <typename T>
    static Buffer of(std::span<const T> items) {
        return Buffer(items.size_bytes(), items.data());
    }
    template <typename T>
    static Buffer of(const std::vector<T>& items) {
        return of(std::span<const T>(items));
    }
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    GLuint id() const { return m_id; }
    size_t size() const { return m_size; }
    explicit operator bool() const { return m_id != 0; }

    void upload(const void* data, size_t bytes, size_t offset = 0);
    // One struct; named apart from upload() so a pointer never binds to it.
    template <typename T>
    void uploadValue(const T& value, size_t offset = 0) {
        static_assert(!std::is_pointer_v<T>, "uploadValue takes the value, not a pointer");
        upload(&value, sizeof(T), offset);
    }
    void download(void* out, size_t bytes, size_t offset = 0) const;
    template <typename T>
    std::vector<T> download(size_t count, size_t offset = 0) const {
        std::vector<T> out(count);
        download(out.data(), count * sizeof(T), offset);
        return out;
    }
    template <typename T>
    T downloadOne(size_t offset = 0) const {
        T value;
        download(&value, sizeof(T), offset);
        return value;
    }
    void clear();  // every byte to zero
    // Bytes [offset, offset + bytes) to zero; both multiples of 4.
    void clearRange(size_t offset, size_t bytes);

    void bindStorage(GLuint binding) const;
    // Bytes [offset, offset + bytes) as the storage block at `binding`; offset must be
    // a multiple of GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT.
    void bindStorageRange(GLuint binding, size_t offset, size_t bytes) const;
    void bindUniform(GLuint binding) const;

private:
    GLuint m_id = 0;
    size_t m_size = 0;
};

}  // namespace pf::gl
