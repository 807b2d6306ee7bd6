// Watertight ray/triangle intersection: Woop, Benthin and Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2(1), 2013. A ray through a shared edge or vertex
// of a closed mesh hits at least one of the triangles there, never slips between.
//   bindings: none (pure functions)
//   defines:  none needed
// The CPU twin is worker/bvh/ray_triangle_reference.cpp, operation for operation:
// every intermediate is `precise` (no fused multiply-add, no reordering), so hit
// decisions, which use only +, -, * and comparisons, agree bit for bit with the CPU.
// Only t, b1, b2 come from divisions (GLSL allows 2.5 ulp there).
//
// One change to the paper: its shear constants Sx = dx/dz, Sy = dy/dz, Sz = 1/dz
// are divisions; we shear by multiplying through by dz (x' = x*dz - dx*z) instead.
// That scales the 2-D plane by dz and U, V, W by dz^2 (same signs, same per-vertex
// transform, so watertightness and the double fallback are unchanged), and gives
// t = (U*Az + V*Bz + W*Cz) / (det * dz).
//
// Limits: no back-face culling; degenerate and edge-on triangles are never hit;
// coordinates relative to the origin up to ~1e11 and down to ~1e-12 (subnormal
// products are flushed on GPUs); direction components below FLT_MIN count as 0.
// The double fallback (GL 4.0 fp64) runs only when an edge function is exactly 0.
#ifndef PF_LIB_RAY_TRIANGLE_GLSL
#define PF_LIB_RAY_TRIANGLE_GLSL

#define RAY_FLT_MIN 1.17549435e-38

// Per-ray constants: axes permuted to (kx, ky, kz), kz the direction's dominant axis,
// kx = kz + 1, ky = kz + 2 (mod 3).
struct RayShear {
    int kz;
    vec3 origin;     // permuted
    vec3 direction;  // permuted, tiny components flushed; direction.z dominant
};

struct TriangleHit {
    float t;   // clamped to [tmin, tmax]
    float b1;  // barycentric weight of v1
    float b2;  // barycentric weight of v2
};

vec3 permuteAxes(vec3 v, int kz) {
    return kz == 0 ? v.yzx : (kz == 1 ? v.zxy : v);
}

// Direction components below FLT_MIN become 0, as on the CPU (GPUs flush them anyway).
vec3 flushTinyDirection(vec3 d) {
    return mix(d, vec3(0.0), lessThan(abs(d), vec3(RAY_FLT_MIN)));
}

RayShear makeRayShear(vec3 origin, vec3 direction) {
    vec3 d = flushTinyDirection(direction);
    vec3 a = abs(d);
    RayShear r;
    r.kz = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
    r.origin = permuteAxes(origin, r.kz);
    r.direction = permuteAxes(d, r.kz);
    return r;
}

// True when the ray meets the triangle (edges and vertices included) at t in
// [tmin, tmax]; `hit` is written only then.
bool intersectTriangle(RayShear ray, vec3 v0, vec3 v1, vec3 v2, float tmin, float tmax,
                       out TriangleHit hit) {
    // Vertices relative to the origin, in the ray's permuted axes.
    precise vec3 a = permuteAxes(v0, ray.kz) - ray.origin;
    precise vec3 b = permuteAxes(v1, ray.kz) - ray.origin;
    precise vec3 c = permuteAxes(v2, ray.kz) - ray.origin;
    float dx = ray.direction.x, dy = ray.direction.y, dz = ray.direction.z;

    // Shear so that the ray runs along +z (2-D plane scaled by dz).
    precise float ax = a.x * dz - dx * a.z;
    precise float ay = a.y * dz - dy * a.z;
    precise float bx = b.x * dz - dx * b.z;
    precise float by = b.y * dz - dy * b.z;
    precise float cx = c.x * dz - dx * c.z;
    precise float cy = c.y * dz - dy * c.z;

    // Edge functions; a zero may be a rounding artefact, so redo all three exactly
    // (products of floats are exact in double).
    precise float u = cx * by - cy * bx;
    precise float v = ax * cy - ay * cx;
    precise float w = bx * ay - by * ax;
    if (u == 0.0 || v == 0.0 || w == 0.0) {
        precise double ud = double(cx) * double(by) - double(cy) * double(bx);
        precise double vd = double(ax) * double(cy) - double(ay) * double(cx);
        precise double wd = double(bx) * double(ay) - double(by) * double(ax);
        u = float(ud);
        v = float(vd);
        w = float(wd);
    }
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
    precise float det = u + v + w;
    if (det == 0.0) return false;

    // t = tNum / den, tested against [tmin, tmax] without dividing.
    precise float tNum = u * a.z + v * b.z + w * c.z;
    precise float den = det * dz;
    if (den < 0.0) {
        tNum = -tNum;
        den = -den;
    }
    precise float lo = tmin * den;
    precise float hi = tmax * den;
    // Written as the positive test so that NaN (from non-finite vertices) misses.
    if (tNum >= lo && tNum <= hi) {
        hit.t = min(max(tNum / den, tmin), tmax);
        hit.b1 = v / det;
        hit.b2 = w / det;
        return true;
    }
    return false;
}

#endif
