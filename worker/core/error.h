// The exceptions for bad input and failed environments. Messages start with the
// function that raised them ("GltfLoader::loadMaterials(): ..."), so a user reading
// one line knows who refused what. Bugs use PF_CHECK (check.h) instead.
#pragma once

#include <stdexcept>
#include <string>

namespace pf {

// A scene file that cannot be loaded: malformed, truncated, out of range, unsafe.
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A render setting that is unknown, of the wrong type, or outside its limits.
class SettingsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// No usable EGL device or OpenGL context (missing extension, too old GL).
class ContextError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A GL error or shader compile/link failure; names the pass that caused it.
class GlError : public std::runtime_error {
public:
    GlError(std::string pass, const std::string& message)
        : std::runtime_error(pass + ": " + message), m_pass(std::move(pass)) {}
    const std::string& pass() const { return m_pass; }

private:
    std::string m_pass;
};

// Reading or writing an image file failed.
class ImageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace pf
