// The exceptions for bad input and failed environments. Messages start with the
// function that raised them ("GltfLoader::loadMaterials(): ..."), so a user reading
// one line knows who refused what. Bugs use PF_CHECK (check.h) instead.
//
// Each also records where it was thrown (file and line, std::source_location), for a
// log line or a debugger; what() stays the user's message.
#pragma once

#include <source_location>
#include <stdexcept>
#include <string>

namespace pf {

// The base of photonfarm's exceptions: a message and the place that threw it.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message, std::source_location where = std::source_location::current())
        : std::runtime_error(message), m_where(where) {}
    const std::source_location& where() const { return m_where; }
    // "file.cpp:123"
    std::string location() const { return std::string(m_where.file_name()) + ":" + std::to_string(m_where.line()); }

private:
    std::source_location m_where;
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
    GlError(std::string pass, const std::string& message, std::source_location where = std::source_location::current())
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
