// Scratch and output buffers of the builders are kept between builds and only
// reallocated when a build needs more than they hold.
#pragma once

#include <cstddef>

#include "gl/buffer.h"

namespace pf {

// Makes `buffer` hold at least `bytes`; its contents are lost (zeroed) when it grows.
inline void growBuffer(gl::Buffer& buffer, size_t bytes) {
    if (!buffer || buffer.size() < bytes) buffer = gl::Buffer(bytes);
}

}  // namespace pf
