// Ray origins offset off a surface so that the next ray cannot hit the surface it
// leaves: Waechter and Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection", Ray Tracing Gems (2019), ch. 6.
//   bindings: none (pure function)
// Away from the origin each coordinate moves a fixed number of ulps (256 * n) along
// the normal, which is relative to |p| and so scale invariant by itself. Near 0, where
// ulps become tiny, the method switches to a fixed offset; the paper's constants for
// that (origin 1/32, float scale 1/65536) assume a scene of size ~1, so here both are
// multiplied by sceneScale (the scene's bounding radius): a scene scaled by 1e-3 or
// 1e4 is offset the same way relative to its size.
// The C++ twin is worker/bvh/ray_offset.cpp, bit for bit (`precise`, no fma).
// Limits: n must be unit length and point to the side the new ray leaves into (flip
// it for transmission); sceneScale <= 0 or NaN is taken as 1.
#ifndef PF_LIB_RAY_OFFSET_GLSL
#define PF_LIB_RAY_OFFSET_GLSL

#define RAY_OFFSET_ORIGIN (1.0 / 32.0)
#define RAY_OFFSET_FLOAT_SCALE (1.0 / 65536.0)
#define RAY_OFFSET_INT_SCALE 256.0

vec3 offsetRayOrigin(vec3 p, vec3 geometricNormal, float sceneScale) {
    float scale = sceneScale > 0.0 ? sceneScale : 1.0;
    ivec3 ulps = ivec3(RAY_OFFSET_INT_SCALE * geometricNormal);
    // Moving the bits of a negative float up moves it away from 0, so flip the sign.
    ivec3 signedUlps = mix(ulps, -ulps, lessThan(p, vec3(0.0)));
    vec3 byUlps = intBitsToFloat(floatBitsToInt(p) + signedUlps);
    precise vec3 byDistance = p + (RAY_OFFSET_FLOAT_SCALE * scale) * geometricNormal;
    return mix(byUlps, byDistance, lessThan(abs(p), vec3(RAY_OFFSET_ORIGIN * scale)));
}

#endif
