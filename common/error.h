// The exceptions for bad input and failed environments. Messages start with the
// function that raised them ("GltfLoader::loadMaterials(): ..."), so a user reading
// one line knows who refused what. Bugs use PF_CHECK (check.h) instead.
//
// Each also records where it was thrown (file and line), for a log line or a debugger;
// what() stays the user's message.
#pragma once

#include <stdexcept>
#include <string>

namespace pf {

// Where an exception was made: std::source_location's two fields, from the builtins
// GCC and Clang share. Debian 12's clang 14 (the fuzz build) cannot compile
// libstdc++ 12's <source_location>, which needs Clang 15's __builtin_source_location.
struct SourceLocation {
    const char* file = "";
    unsigned line = 0;
    static constexpr SourceLocation current(const char* file = __builtin_FILE(), unsigned line = __builtin_LINE()) {
        return {file, line};
    }
    const char* file_name() const { return file; }
};

// The base of photonfarm's exceptions: a message and the place that threw it.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message, SourceLocation where = SourceLocation::current())
        : std::runtime_error(message), m_where(where) {}
    const SourceLocation& where() const { return m_where; }
    // "file.cpp:123"
    std::string location() const { return std::string(m_where.file_name()) + ":" + std::to_string(m_where.line); }

private:
    SourceLocation m_where;
};

// A scene file that cannot be loaded: malformed, truncated, out of range, unsafe.
class SceneError : public Error {
public:
    using Error::Error;
};

// A render setting that is unknown, of the wrong type, or outside its limits.
class SettingsError : public Error {
public:
    using Error::Error;
};

// No usable EGL device or OpenGL context (missing extension, too old GL).
class ContextError : public Error {
public:
    using Error::Error;
};

// A GL error or shader compile/link failure; names the pass that caused it.
class GlError : public Error {
public:
    GlError(std::string pass, const std::string& message, SourceLocation where = SourceLocation::current())
        : Error(pass + ": " + message, where), m_pass(std::move(pass)) {}
    const std::string& pass() const { return m_pass; }

private:
    std::string m_pass;
};

// Reading or writing an image file failed.
class ImageError : public Error {
public:
    using Error::Error;
};

}  // namespace pf
