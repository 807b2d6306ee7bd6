// Ray origins offset off a surface so that the next ray cannot hit the surface it
// leaves: Waechter and Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection", Ray Tracing Gems (2019), ch. 6.
//   bindings: none (pure function)
// Away from the origin each coordinate moves a fixed number of ulps (256 * n) along
// the normal, which is relative to |p| and so scale invariant by itself. Near 0, where
// ulps become tiny, the method switches to a fixed offset; the paper's constants for
// that (origin 1/32, float scale 1/65536) assume coordinates of size ~1, so here both
// are multiplied by `scale`: the largest coordinate of the triangle p was interpolated
// from (rayOffsetScale), which bounds p's rounding error. A scene scaled by 1e-3 or
// 1e4 is offset the same way relative to its size, and a room near the camera keeps
// offsets of its own size however far away the rest of the scene reaches (issue 20:
// the scene's bounding radius made them a third of the room for two rooms 1e5 apart).
// The C++ twin is worker/bvh/ray_offset.cpp, bit for bit (`precise`, no fma).
// Limits: n must be unit length and point to the side the new ray leaves into (flip
// it for transmission); scale <= 0 or NaN is taken as 1.
#ifndef PF_LIB_RAY_OFFSET_GLSL
#define PF_LIB_RAY_OFFSET_GLSL

#define RAY_OFFSET_ORIGIN (1.0 / 32.0)
#define RAY_OFFSET_FLOAT_SCALE (1.0 / 65536.0)
#define RAY_OFFSET_INT_SCALE 256.0

// The largest coordinate magnitude of a triangle: the scale of its points' rounding.
float rayOffsetScale(vec3 v0, vec3 v1, vec3 v2) {
    vec3 m = max(max(abs(v0), abs(v1)), abs(v2));
    return max(m.x, max(m.y, m.z));
}

vec3 offsetRayOrigin(vec3 p, vec3 geometricNormal, float offsetScale) {
    float scale = offsetScale > 0.0 ? offsetScale : 1.0;
    ivec3 ulps = ivec3(RAY_OFFSET_INT_SCALE * geometricNormal);
    // Moving the bits of a negative float up moves it away from 0, so flip the sign.
    ivec3 signedUlps = mix(ulps, -ulps, lessThan(p, vec3(0.0)));
    vec3 byUlps = intBitsToFloat(floatBitsToInt(p) + signedUlps);
    precise vec3 byDistance = p + (RAY_OFFSET_FLOAT_SCALE * scale) * geometricNormal;
    return mix(byUlps, byDistance, lessThan(abs(p), vec3(RAY_OFFSET_ORIGIN * scale)));
}

#endif
