// Camera rays for one wave of pixels (Purcell et al. 2003, §2.4: the eye pass starts
// with one jittered ray per pixel). Pixel = u_firstPixel + path index; row 0 is the
// top of the image. Also clears this pass's radiance of each path.
//   in:  FrameBlock (camera, image size, pass, seed)
//   out: RAYS_IN[path], PASS_RADIANCE[path] = 0
#define WAVEFRONT_RAYS
#define WAVEFRONT_RADIANCE
#include "lib/dispatch.glsl"
#include "lib/frame.glsl"
#include "lib/pixel_sequence.glsl"
#include "lib/wavefront.glsl"

layout(local_size_x = WORKGROUP_SIZE) in;

uniform uint u_firstPixel;
uniform uint u_pathCount;
uniform uint u_slotLayers;
uniform uint u_waveSize;

void main() {
    uint path = globalIndex();
    if (path >= u_pathCount) return;
    uint pixel = u_firstPixel + path;
    uint x = pixel % imageWidth(), y = pixel / imageWidth();

    // The pixel's own jitter over passes (lib/pixel_sequence.glsl): its samples cover it evenly.
    vec2 jitter = pixelSequencePair(jobSeed(), sequenceHalf(), sequenceSample(), pixel, PIXEL_SEQUENCE_CAMERA, 0u);
    vec2 ndc = vec2((float(x) + jitter.x) / float(imageWidth()) * 2.0 - 1.0,
                    1.0 - (float(y) + jitter.y) / float(imageHeight()) * 2.0);
    float tanHalf = frame.camera.x, aspect = frame.camera.y;
    vec3 dirCamera = normalize(vec3(ndc.x * tanHalf * aspect, ndc.y * tanHalf, -1.0));

    GpuRay ray;
    ray.origin = vec4((frame.worldFromCamera * vec4(0.0, 0.0, 0.0, 1.0)).xyz, 0.0);
    ray.direction = vec4(normalize(mat3(frame.worldFromCamera) * dirCamera), 0.0);
    ray.throughput = vec4(1.0, 1.0, 1.0, 0.0);
    ray.meta = uvec4(path, 0u, pixel, 0u);
    raysIn[path] = ray;
    for (uint layer = 0u; layer < u_slotLayers; ++layer) passRadiance[path + layer * u_waveSize] = vec4(0.0);
}
