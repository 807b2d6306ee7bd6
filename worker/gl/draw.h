// The only way raster work is launched: `draw("photons: stencil route", program,
// target, state, Primitive::kPoints, n)`, the twin of dispatch() (dispatch.h). Each
// draw opens a KHR_debug group with its name, times itself through the installed
// GpuProfiler, applies the fixed-function state it is given (viewport, stencil,
// colour writes) and puts back GL's defaults afterwards, ends with a memory barrier
// so later passes see its framebuffer and storage writes, and raises any GL error as
// GlError naming the pass. There are no vertex buffers: shaders read gl_VertexID.
#pragma once

#include <cstdint>
#include <string_view>

#include "gl/framebuffer.h"
#include "gl/gl.h"
#include "gl/graphics_program.h"

namespace pf::gl {

struct StencilState {
    bool enabled = false;
    GLenum func = GL_ALWAYS;
    GLint ref = 0;
    GLuint readMask = 0xff;
    GLuint writeMask = 0xff;
    GLenum onStencilFail = GL_KEEP;
    GLenum onDepthFail = GL_KEEP;
    GLenum onPass = GL_KEEP;
};

struct DrawState {
    Rect viewport;
    StencilState stencil;
    bool colorWrites = true;
};

enum class Primitive : GLenum { kPoints = GL_POINTS, kTriangles = GL_TRIANGLES };

// Draws `vertices` vertices into `target`; shaders may set gl_PointSize.
void draw(std::string_view name, const GraphicsProgram& program, const Framebuffer& target,
          const DrawState& state, Primitive primitive, uint32_t vertices);

// The largest gl_PointSize the rasteriser honours (GL_POINT_SIZE_RANGE's maximum).
float maxPointSize();

}  // namespace pf::gl
