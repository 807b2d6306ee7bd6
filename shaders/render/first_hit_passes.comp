// The render passes a compositor reads (docs/render_passes.md): what each camera ray of
// the wave met first, added to its pixel's sums. Dispatched after the first intersect of
// a wave (depth 0), when RAYS_IN holds the camera rays and HITS their closest hits, and
// only when the settings list a pass (RenderSettings::renderPasses); a default render
// neither compiles nor runs it. Each pass is its own variant define, so a render that
// asks for depth alone reads no surface. With PASS_ALBEDO it also runs after the later
// intersects (u_depth > 0): the albedo follows mirrors and glass, as Cycles' Denoising
// Albedo does, to the first surface that is not purely specular, times the path's
// throughput there (a tinted mirror tints it); PASS_DENOISING_NORMAL takes the shading
// normal there.
//   in:  RAYS_IN[0 .. queue.rayCount), HITS (the same), FrameBlock (camera, pass), the
//        scene's triangles, shading, vertices and materials; TRIANGLE_NODES (PASS_OBJECT_INDEX)
//   out: FIRST_HIT_PIXELS[pixel - u_bandFirst] (GpuFirstHitPixel): the sums of
//        normal, depth, position and albedo over the samples that hit, the samples seen,
//        and the node and material of the sample nearest the pixel's centre
// One thread a camera ray, and a wave holds each pixel once, so no two threads write
// one pixel: plain read-modify-write, no atomics. The nearest sample's sub-pixel place
// is recovered from its direction (the inverse of camera_rays.comp's projection), so
// this pass does not depend on how the camera jitter is drawn.
// Limits: a sample whose specular chain escapes or ends at maxDepth adds no albedo; an
// escaped camera ray adds to the samples seen only (its depth, normal, position and
// albedo are not averaged in).
#define WAVEFRONT_RAYS
#include "lib/dispatch.glsl"
#include "lib/frame.glsl"
#include "lib/wavefront.glsl"
#include "lib/surface.glsl"

#ifndef PASS_DEPTH
#define PASS_DEPTH 0
#endif
#ifndef PASS_NORMAL
#define PASS_NORMAL 0
#endif
#ifndef PASS_POSITION
#define PASS_POSITION 0
#endif
#ifndef PASS_ALBEDO
#define PASS_ALBEDO 0
#endif
#ifndef PASS_DENOISING_NORMAL
#define PASS_DENOISING_NORMAL 0
#endif
#ifndef PASS_OBJECT_INDEX
#define PASS_OBJECT_INDEX 0
#endif
#ifndef PASS_MATERIAL_INDEX
#define PASS_MATERIAL_INDEX 0
#endif
// The passes read where the path leaves mirrors and glass (Cycles' denoising data).
#define PAST_SPECULAR (PASS_ALBEDO || PASS_DENOISING_NORMAL)
#define NEEDS_SURFACE (PASS_NORMAL || PASS_POSITION || PAST_SPECULAR)

layout(local_size_x = WORKGROUP_SIZE) in;

layout(std430, binding = BINDING_FIRST_HIT_PIXELS) restrict buffer FirstHitPixels { GpuFirstHitPixel pixels[]; };
#if PASS_OBJECT_INDEX
layout(std430, binding = BINDING_TRIANGLE_NODES) readonly buffer TriangleNodes { uint triangleNodes[]; };
#endif

#define NO_NODE 0xffffffffu  // a triangle of a scene made in code

uniform uint u_depth;      // the bounce whose rays RAYS_IN holds (0: the camera rays)
uniform uint u_waveSize;   // radiance slots per layer: slot >= it is a gather ray
uniform uint u_bandFirst;  // the band's first pixel: FIRST_HIT_PIXELS holds the band alone

// Squared distance, in pixels, from the pixel's centre to where `direction` crosses it.
float distanceToCentre(vec3 direction, uint x, uint y) {
    vec3 d = transpose(mat3(frame.worldFromCamera)) * direction;  // a uniform scale cancels below
    float tanHalf = frame.camera.x, aspect = frame.camera.y;
    vec2 ndc = vec2(d.x / (-d.z * tanHalf * aspect), d.y / (-d.z * tanHalf));
    vec2 inPixel = vec2((ndc.x + 1.0) * 0.5 * float(imageWidth()) - float(x),
                        (1.0 - ndc.y) * 0.5 * float(imageHeight()) - float(y));
    vec2 off = inPixel - vec2(0.5);
    return dot(off, off);
}

// Purely specular: a smooth material without a diffuse part (its metal and its glass
// lobes cover it all); the albedo is read past it.
bool purelySpecular(GpuMaterial m) {
    float metallic = m.lobes.x, transmission = m.lobes.y;
    return m.lobes.w < MATERIAL_SMOOTH_ROUGHNESS && metallic + (1.0 - metallic) * transmission >= 1.0 - 1e-6;
}

#if PAST_SPECULAR
// The albedo and denoising normal at `s` unless it is purely specular; index.w marks the
// pass whose sample has them, so each sample adds one.
void addPastSpecular(inout GpuFirstHitPixel p, GpuRay ray, Surface s) {
    float stamp = float(passIndex() + 1u);
    if (p.index.w == stamp || purelySpecular(materialAt(s))) return;
#if PASS_ALBEDO
    p.albedo.rgb += ray.throughput.rgb * baseColorAt(s);
#endif
#if PASS_DENOISING_NORMAL
    p.denoisingNormal.xyz += s.shadingNormal;
#endif
    p.index.w = stamp;
}
#endif

void main() {
    uint i = globalIndex();
    if (i >= queue.rayCount) return;
    GpuRay ray = raysIn[i];
    GpuHit hit = hits[i];
    uint pixel = ray.meta.z;
    GpuFirstHitPixel p = pixels[pixel - u_bandFirst];
    if (u_depth > 0u) {
#if PAST_SPECULAR
        // Only the eye path's own continuation through a mirror or glass (no gather or
        // emission-only ray), and only until its sample has its albedo.
        if (ray.meta.w != 0u || ray.meta.x >= u_waveSize || hit.triangle == NO_HIT) return;
        if (p.index.w == float(passIndex() + 1u)) return;
        addPastSpecular(p, ray, surfaceAt(hit, ray.direction.xyz));
        pixels[pixel - u_bandFirst] = p;
#endif
        return;
    }
    uint x = pixel % imageWidth(), y = pixel / imageWidth();
    bool hitSomething = hit.triangle != NO_HIT;
    p.albedo.w += 1.0;

    if (hitSomething) {
        p.positionHits.w += 1.0;
#if PASS_DEPTH
        // Cycles' Z: camera-space depth along the view axis (camera_z_depth), not the ray length.
        vec3 forward = -normalize(frame.worldFromCamera[2].xyz);
        p.normalDepth.w += hit.t * dot(ray.direction.xyz, forward);
#endif
#if NEEDS_SURFACE
        Surface s = surfaceAt(hit, ray.direction.xyz);
#if PASS_NORMAL
        p.normalDepth.xyz += s.shadingNormal;
#endif
#if PASS_POSITION
        p.positionHits.xyz += s.position;
#endif
#if PAST_SPECULAR
        addPastSpecular(p, ray, s);
#endif
#endif
    }

#if PASS_OBJECT_INDEX || PASS_MATERIAL_INDEX
    // Blender does not average index passes: keep the sample nearest the centre.
    float d2 = distanceToCentre(ray.direction.xyz, x, y);
    if (p.albedo.w == 1.0 || d2 < p.index.x) {
        p.index.xyz = vec3(d2, -1.0, -1.0);
        if (hitSomething) {
#if PASS_OBJECT_INDEX
            uint node = triangleNodes[hit.triangle];
            p.index.y = node == NO_NODE ? -1.0 : float(node);
#endif
#if PASS_MATERIAL_INDEX
            p.index.z = float(SHADING_MATERIAL(shadingAt(hit.triangle).meta));
#endif
        }
    }
#endif
    pixels[pixel - u_bandFirst] = p;
}
