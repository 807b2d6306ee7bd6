// The C++/GLSL common subset. Headers in shaders/shared/ are included both by GLSL
// (through the shader assembler) and by C++; this prelude maps GLSL's types onto GLM
// under __cplusplus so one declaration serves both sides. Members are vec4/uvec4/mat4
// or 4-byte scalars in std430 order with explicit padding: no bare vec3 anywhere.
#ifndef PF_SHARED_PRELUDE_H
#define PF_SHARED_PRELUDE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
#define PF_SHARED_BEGIN namespace pf::gpu { \
    using vec2 = glm::vec2; using vec4 = glm::vec4; using uvec4 = glm::uvec4; \
    using ivec4 = glm::ivec4; using mat4 = glm::mat4; using uint = std::uint32_t;
#define PF_SHARED_END }
#define PF_STRUCT(name) struct alignas(16) name
#define PF_CONST(type, name, value) inline constexpr type name = value;
#else
#define PF_SHARED_BEGIN
#define PF_SHARED_END
#define PF_STRUCT(name) struct name
#define PF_CONST(type, name, value) const type name = value;
#endif

#endif
