// Ray origins offset off a surface so that the next ray cannot hit the surface it
// leaves (Waechter and Binder, Ray Tracing Gems, ch. 6), scaled to the triangle the
// point lies on: the C++ twin of shaders/lib/ray_offset.glsl, bit for bit. See that
// file for the method.
#pragma once

#include <glm/glm.hpp>

namespace pf {

inline constexpr float kRayOffsetOrigin = 1.0f / 32.0f;         // times the offset scale
inline constexpr float kRayOffsetFloatScale = 1.0f / 65536.0f;  // times the offset scale
inline constexpr float kRayOffsetIntScale = 256.0f;             // ulps per unit normal

// The offset scale of points on the triangle (v0, v1, v2): its largest coordinate
// magnitude, which bounds their rounding error.
float rayOffsetScale(glm::vec3 v0, glm::vec3 v1, glm::vec3 v2);

// `p` moved off its surface along the unit normal `n` (the side the new ray leaves
// into); offsetScale is rayOffsetScale of p's triangle (<= 0 or NaN is taken as 1).
glm::vec3 offsetRayOrigin(glm::vec3 p, glm::vec3 n, float offsetScale);

}  // namespace pf
