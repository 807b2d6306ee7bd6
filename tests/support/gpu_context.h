// The process-wide GL context for tests labelled `gpu`. Made on first use on the
// calling thread; a machine without any EGL device fails the test loudly (a GPU
// test that silently skips would hide a broken CI image).
#pragma once

#include "gl/egl_context.h"

namespace pf::test {

gl::EglContext& gpuContext();

}  // namespace pf::test
