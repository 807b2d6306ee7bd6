// GLSL sources embedded at build time (shaders/CMakeLists.txt) and assembled into
// programs. A program is `#version 450 core`, the variant's #defines, then the main
// file with its `#include "dir/file"` lines expanded (each file once), with
// `#line 1 N` before every chunk so that a driver's "N:41" maps back to a file.
// "Once" is where the file first appears, preprocessor or not: a file first included
// inside an `#if` that is false is gone for every later include too, so a shader
// includes what it needs outside its variant blocks (render/estimate.comp does).
// PHOTONFARM_SHADER_DIR=<dir> reads sources from disk instead, for shader work
// without rebuilding.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pf::gl {

using Defines = std::vector<std::pair<std::string, std::string>>;

struct AssembledSource {
    std::string text;
    std::vector<std::string> files;  // source-string number -> path ("<defines>" is 0)
    // Rewrites a driver log ("3:41(7): error ...", "3(41) : error ...") to
    // "shaders/lib/rng.glsl:41(7): error ...".
    std::string rewriteLog(const std::string& log) const;
};

// The text of shaders/<path>; throws GlError when there is no such file.
std::string shaderSource(std::string_view path);
std::vector<std::string> embeddedShaderPaths();

AssembledSource assembleShader(std::string_view mainPath, const Defines& defines);

}  // namespace pf::gl
