#include "gl/buffer.h"

#include <utility>

#include "common/check.h"

namespace pf::gl {

Buffer::Buffer(size_t bytes, const void* data) : m_size(bytes) {
    glCreateBuffers(1, &m_id);
    // Storage is rounded up to 16 bytes so that clear() (32-bit words) and std430
    // arrays always fit; the data, if any, is uploaded after.
    const size_t storage = bytes == 0 ? 16 : (bytes + 15) / 16 * 16;
    glNamedBufferStorage(m_id, static_cast<GLsizeiptr>(storage), nullptr, GL_DYNAMIC_STORAGE_BIT);
    clear();
    if (data && bytes) upload(data, bytes);
}

Buffer::~Buffer() {
    if (m_id) glDeleteBuffers(1, &m_id);
}

Buffer::Buffer(Buffer&& other) noexcept
    : m_id(std::exchange(other.m_id, 0)), m_size(std::exchange(other.m_size, 0)) {}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
    if (this != &other) {
        if (m_id) glDeleteBuffers(1, &m_id);
        m_id = std::exchange(other.m_id, 0);
        m_size = std::exchange(other.m_size, 0);
    }
    return *this;
}

void Buffer::upload(const void* data, size_t bytes, size_t offset) {
    PF_CHECK_LE(offset + bytes, m_size);
    if (bytes) glNamedBufferSubData(m_id, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

void Buffer::download(void* out, size_t bytes, size_t offset) const {
    PF_CHECK_LE(offset + bytes, m_size);
    if (!bytes) return;
    // Make compute writes visible to the read-back.
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    glGetNamedBufferSubData(m_id, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), out);
}

void Buffer::clear() {
    const GLuint zero = 0;
    glClearNamedBufferData(m_id, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
}

void Buffer::clearRange(size_t offset, size_t bytes) {
    const GLuint zero = 0;
    glClearNamedBufferSubData(m_id, GL_R32UI, GLintptr(offset), GLsizeiptr(bytes), GL_RED_INTEGER, GL_UNSIGNED_INT,
                              &zero);
}

void Buffer::bindStorage(GLuint binding) const {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, m_id);
}

void Buffer::bindStorageRange(GLuint binding, size_t offset, size_t bytes) const {
    glBindBufferRange(GL_SHADER_STORAGE_BUFFER, binding, m_id, GLintptr(offset), GLsizeiptr(bytes));
}

void Buffer::bindUniform(GLuint binding) const {
    glBindBufferBase(GL_UNIFORM_BUFFER, binding, m_id);
}

}  // namespace pf::gl
