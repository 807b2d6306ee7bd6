// Light-path vertices connected to the camera (the light tracer's estimator, as vertex
// connection and merging uses it: Georgiev et al. 2012), and the weights that share a
// caustic between that connection and the caustic map's merge at the eye's first hit.
//
// The pinhole camera of camera_rays.comp samples one ray per pixel per pass, uniform in
// the pixel (a box filter), so a pass's eye samples land on a surface point x with
// density per area
//   p_eye(x) = cos_x / (A_pixel d^2 cos^3 theta_c)
// (d the distance to the lens, theta_c the angle off the view axis, A_pixel a pixel's
// area on the image plane at distance 1). A light vertex of flux Phi on a Lambertian
// surface then adds Phi (albedo / pi) p_eye(x) to the pixel x projects to: the pixel's
// mean of the radiance the photon reflects toward the lens.
// Weights (balance heuristic over the two ways to make the path light -> mirrors and
// glass -> x -> lens): merging gathers the photons within R of the query, so its
// density relative to the connection's is rho = pi R^2 p_eye(x), with R the pixel's
// SPPM radius this pass (at most sharedMergeRadius); the connection weighs 1 / (1 + rho),
// the merge rho / (1 + rho).
// A pixel without a radius yet (its seeding pass) leaves the path to the connection.
// The pixel sums are 64-bit fixed point (two uints, carry by hand): integer adds in
// any order give the same sum, so one seed gives one image.
#ifndef PF_LIB_CAMERA_CONNECTION_GLSL
#define PF_LIB_CAMERA_CONNECTION_GLSL

#include "lib/frame.glsl"

// Fixed point of the splat: 2^-20 of a unit of radiance (sums up to 2^44).
#define CAMERA_SPLAT_SCALE 1048576.0

struct CameraView {
    bool visible;    // in front of the lens and inside the image
    uint pixel;      // row-major, row 0 at the top (camera_rays.comp)
    vec3 toCamera;   // unit, from x
    float distance;  // to the lens
    float density;   // p_eye(x), eye samples per unit area per pass
};

// Where x (normal n) shows in the image, ignoring what lies between: |cos| at x, since
// which side of a surface faces the lens is the visibility ray's question (it starts
// off the side the photon came from, so the surface itself blocks the other side).
CameraView cameraView(vec3 x, vec3 n) {
    CameraView v;
    v.visible = false;
    v.pixel = 0u;
    v.density = 0.0;
    vec3 lens = frame.worldFromCamera[3].xyz;
    vec3 d = lens - x;
    v.distance = length(d);
    v.toCamera = d / max(v.distance, 1e-30);
    float cosX = abs(dot(v.toCamera, n));
    if (!(cosX > 0.0) || !(v.distance > 0.0)) return v;
    vec3 c = inverse(mat3(frame.worldFromCamera)) * (-d);  // camera space, looking down -z
    if (!(c.z < 0.0)) return v;
    float tanHalf = frame.camera.x, aspect = frame.camera.y;
    vec2 s = c.xy / -c.z;  // on the image plane at distance 1
    vec2 ndc = vec2(s.x / (tanHalf * aspect), s.y / tanHalf);
    if (!(abs(ndc.x) < 1.0 && abs(ndc.y) < 1.0)) return v;
    uint w = imageWidth(), h = imageHeight();
    uint px = min(uint((ndc.x + 1.0) * 0.5 * float(w)), w - 1u);
    uint py = min(uint((1.0 - ndc.y) * 0.5 * float(h)), h - 1u);
    v.pixel = py * w + px;
    float cosC2 = 1.0 / (1.0 + dot(s, s));  // cos^2 of the angle off the axis
    float pixelArea = (2.0 * tanHalf * aspect / float(w)) * (2.0 * tanHalf / float(h));
    v.density = cosX / (pixelArea * v.distance * v.distance * cosC2 * sqrt(cosC2));
    v.visible = true;
    return v;
}

// A merge that shares its path with a connection gathers within at most
// CAMERA_MERGE_FOOTPRINTS pixel footprints (a footprint's side is 1 / sqrt(p_eye)), so
// rho <= pi 2^2 and the blur of a caustic's edge stays within two pixels; the pixel's
// SPPM radius still shrinks below it (consistency). On caustic_ring at 256x256 one,
// two and no limit gave relMSE 9.9e-4, 9.8e-4 and 9.8e-4 at 128 passes (bench/README.md,
// "Camera connections"), two and none 1.6e-3 at 16, one 2.1e-3: two keeps the edges.
#define CAMERA_MERGE_FOOTPRINTS 2.0
float sharedMergeRadius(float density) { return density > 0.0 ? CAMERA_MERGE_FOOTPRINTS * inversesqrt(density) : 3.0e38; }

// The merge's density over the connection's (see above); R <= 0: no merge this pass.
float mergeOverConnection(float R, float density) { return R > 0.0 ? 3.14159265 * R * R * density : 0.0; }
float connectionWeight(float R, float density) { return 1.0 / (1.0 + mergeOverConnection(R, density)); }
float mergeWeight(float R, float density) {
    float rho = mergeOverConnection(R, density);
    return rho / (1.0 + rho);
}

#endif
