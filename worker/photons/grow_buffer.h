// Scratch and output buffers of the builders are kept between builds and only
// reallocated when a build needs more than they hold.
#pragma once

#include <cstddef>

#include "gl/buffer.h"

namespace pf {

// Makes `buffer` hold at least `bytes`; its contents are lost (zeroed) when it grows.
// True when it did (a new buffer: views made over the old one must be remade).
inline bool growBuffer(gl::Buffer& buffer, size_t bytes) {
    if (buffer && buffer.size() >= bytes) return false;
    buffer = gl::Buffer(bytes);
    return true;
}

}  // namespace pf
