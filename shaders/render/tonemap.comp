// Display image from the resolved radiance: exposure (in stops), a tone curve, and
// the sRGB transfer function, packed as RGBA8 for PNG previews and tiles.
//   in:  RESOLVED[3 * pixel + c]
//   out: DISPLAY[pixel] = packUnorm4x8(sRGB, alpha 1)
// u_curve: 0 = clamp (exact up to 1), 1 = ACES filmic fit (Narkowicz 2015).
#include "lib/dispatch.glsl"
#include "shared/bindings.h"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_RESOLVED) readonly buffer Resolved { float resolved[]; };
layout(std430, binding = BINDING_DISPLAY) writeonly buffer Display { uint display[]; };

uniform uint u_pixelCount;
uniform float u_exposure;
uniform uint u_curve;

vec3 aces(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 encodeSrgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

void main() {
    uint p = globalIndex();
    if (p >= u_pixelCount) return;
    vec3 c = vec3(resolved[3u * p], resolved[3u * p + 1u], resolved[3u * p + 2u]) * exp2(u_exposure);
    if (any(isnan(c))) c = vec3(0.0);
    if (u_curve == 1u) c = aces(c);
    display[p] = packUnorm4x8(vec4(encodeSrgb(c), 1.0));
}
