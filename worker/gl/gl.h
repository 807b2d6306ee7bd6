// The one place that includes OpenGL's headers. Entry points come straight from
// GLVND's libOpenGL (OpenGL 4.5 core exports every function we use), so no loader.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
