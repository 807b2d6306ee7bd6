#include "gl/shader_stage.h"

#include "common/error.h"
#include "common/log.h"
#include "gl/gl_debug.h"

namespace pf::gl {

std::string infoLog(GLuint object, bool isProgram) {
    GLint length = 0;
    if (isProgram) glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    else glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(length > 0 ? static_cast<size_t>(length) : 0, '\0');
    if (length > 0) {
        if (isProgram) glGetProgramInfoLog(object, length, nullptr, log.data());
        else glGetShaderInfoLog(object, length, nullptr, log.data());
    }
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

GLuint compileStage(GLenum stage, const AssembledSource& source, const std::string& pass) {
    GLuint shader = glCreateShader(stage);
    const char* text = source.text.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    const std::string log = source.rewriteLog(infoLog(shader, false));
    if (!ok) {
        glDeleteShader(shader);
        discardPendingErrors();  // the driver's own report of this failure
        throw GlError(pass, "compilation of shaders/" + source.files.at(1) + " failed:\n" + log);
    }
    if (!log.empty() && log != "\n") log::debug(pass + ": compiler says:\n" + log);
    return shader;
}

GLuint linkProgram(std::initializer_list<GLuint> stages,
                   std::initializer_list<const AssembledSource*> sources, const std::string& pass) {
    GLuint program = glCreateProgram();
    for (GLuint s : stages) glAttachShader(program, s);
    glLinkProgram(program);
    for (GLuint s : stages) glDeleteShader(s);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        // Link errors name no source string reliably; every stage's rewrite is tried.
        std::string log = infoLog(program, true);
        for (const AssembledSource* s : sources) log = s->rewriteLog(log);
        glDeleteProgram(program);
        discardPendingErrors();
        throw GlError(pass, "link failed:\n" + log);
    }
    return program;
}

void setUniform(GLuint program, const char* name, GLuint value) {
    glProgramUniform1ui(program, glGetUniformLocation(program, name), value);
}
void setUniform(GLuint program, const char* name, GLint value) {
    glProgramUniform1i(program, glGetUniformLocation(program, name), value);
}
void setUniform(GLuint program, const char* name, float value) {
    glProgramUniform1f(program, glGetUniformLocation(program, name), value);
}
void setUniform(GLuint program, const char* name, const glm::vec4& value) {
    glProgramUniform4f(program, glGetUniformLocation(program, name), value.x, value.y, value.z, value.w);
}

}  // namespace pf::gl
