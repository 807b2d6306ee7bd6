// Ray origins offset off a surface so that the next ray cannot hit the surface it
// leaves (Waechter and Binder, Ray Tracing Gems, ch. 6), scaled to the scene: the
// C++ twin of shaders/lib/ray_offset.glsl, bit for bit. See that file for the method.
#pragma once

#include <glm/glm.hpp>

namespace pf {

inline constexpr float kRayOffsetOrigin = 1.0f / 32.0f;         // times sceneScale
inline constexpr float kRayOffsetFloatScale = 1.0f / 65536.0f;  // times sceneScale
inline constexpr float kRayOffsetIntScale = 256.0f;             // ulps per unit normal

// `p` moved off its surface along the unit normal `n` (the side the new ray leaves
// into); sceneScale is the scene's bounding radius (<= 0 or NaN is taken as 1).
glm::vec3 offsetRayOrigin(glm::vec3 p, glm::vec3 n, float sceneScale);

}  // namespace pf
