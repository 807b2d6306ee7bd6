// What compute and graphics programs share: compiling one assembled stage, linking,
// the driver's info log, and plain uniforms. Failures raise GlError naming `pass`,
// with the log rewritten to file:line (AssembledSource::rewriteLog).
#pragma once

#include <initializer_list>
#include <string>

#include <glm/glm.hpp>

#include "gl/gl.h"
#include "gl/shader_library.h"

namespace pf::gl {

std::string infoLog(GLuint object, bool isProgram);
GLuint compileStage(GLenum stage, const AssembledSource& source, const std::string& pass);
// Links the stages (and deletes them); `sources` rewrite the link log.
GLuint linkProgram(std::initializer_list<GLuint> stages,
                   std::initializer_list<const AssembledSource*> sources, const std::string& pass);

// Unknown names are ignored: the compiler may have removed an unused uniform.
void setUniform(GLuint program, const char* name, GLuint value);
void setUniform(GLuint program, const char* name, GLint value);
void setUniform(GLuint program, const char* name, float value);
void setUniform(GLuint program, const char* name, const glm::vec4& value);

}  // namespace pf::gl
