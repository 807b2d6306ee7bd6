// std430 structs that the GLSL passes and the C++ engine both see. Each struct is
// checked on the C++ side by static_asserts (worker/gl/gpu_types.h) and on the GPU
// by tests/gpu/gl/shared_layout_test.cpp, which reads back a shader-written instance.
#ifndef PF_SHARED_TYPES_H
#define PF_SHARED_TYPES_H

#include "shared/prelude.h"

// Material lobes; a material is a stochastic mix of them (see GpuMaterial).
#define MATERIAL_FLAG_THIN_WALLED 1u   // transmission without refraction (glTF thin wall)
#define MATERIAL_FLAG_DOUBLE_SIDED 2u  // emits from both faces
#define MATERIAL_FLAG_ALPHA_MASK 4u    // glTF alphaMode MASK: there where alpha >= cutoff
#define MATERIAL_FLAG_ALPHA_BLEND 8u   // glTF alphaMode BLEND: there with probability alpha
#define MATERIAL_FLAG_SECOND_UV_SET 16u  // corners are GpuVertex pairs: the second holds uv set 1
// The emissive texture of a material's meta.y (NO_TEXTURE for none).
#define MATERIAL_EMISSIVE_TEXTURE(meta) ((meta).y >= 0x10000u ? ((meta).y >> 16u) - 1u : NO_TEXTURE)

#define LIGHT_TRIANGLE 0u
#define LIGHT_POINT 1u
#define LIGHT_SPOT 2u
#define LIGHT_DIRECTIONAL 3u
#define LIGHT_ENVIRONMENT 4u  // radiance from infinity (lib/environment_light.glsl)

PF_SHARED_BEGIN

// Triangle positions in world space, in BVH leaf order. v0.w is 1 on the last
// triangle of each BVH leaf and 0 on the others (lib/bvh_traverse.glsl stops a leaf
// there, so a leaf reference needs no count); v1.w, v2.w unused (0).
PF_STRUCT(GpuTriangle) {
    vec4 v0;
    vec4 v1;
    vec4 v2;
};

// Per-triangle shading data, same order as GpuTriangle, 16 bytes: the triangle's
// corners as indices into the vertex array (GpuVertex), so that corners with the same
// normal and uv are stored once (worker/render/scene_packing.cpp). Positions stay in
// GpuTriangle, per triangle: the traversal's inner loop reads one 48-byte record
// instead of an index and three dependent vertex fetches.
PF_STRUCT(GpuTriangleShading) {
    uvec4 meta;  // xyz: GpuVertex index of v0, v1, v2; w: SHADING_MATERIAL and, bits
                 // 29-31, SHADING_HANDEDNESS (bit k: corner k's bitangent is -cross(n, t))
};
#define SHADING_MATERIAL(meta) ((meta).w & 0x1fffffffu)
#define SHADING_HANDEDNESS(meta) ((meta).w >> 29u)
#define SHADING_HANDEDNESS_SHIFT 29u

// Shading data of one vertex, 16 bytes, shared by the triangle corners that index it.
// A corner of a material with MATERIAL_FLAG_SECOND_UV_SET indexes two consecutive
// records: the second's uv is the material's second uv set (its other words 0), so
// only such corners pay for it and no binding is added.
PF_STRUCT(GpuVertex) {
    uint normal;   // unit normal, octahedral in two snorm16 (lib/octahedral.glsl)
    uint tangent;  // the normal map's tangent, octahedral the same way; 0 without one
    vec2 uv;       // the material's first uv set (Scene::uvs), float: exact, whatever
                   // range the uvs span
};

// A BVH node, 32 bytes. Interior nodes (count == 0) have their two children at
// `offset` and `offset + 1`; leaves hold triangles [offset, offset + count).
// The w components carry offset and count as float bits (uintBitsToFloat).
PF_STRUCT(GpuBvhNode) {
    vec4 boundsMin;  // xyz, w = uintBitsToFloat(offset)
    vec4 boundsMax;  // xyz, w = uintBitsToFloat(count)
};

// A node of the 4-wide BVH that the GPU traverses (collapsed from the binary one by
// worker/bvh/bvh_wide.cpp), 64 bytes: the boxes of its up to BVH_WIDTH children,
// quantised to 8 bits a plane in the node's own frame (Ylitie, Karras and Laine,
// "Efficient Incoherent Ray Traversal on GPUs Through Compressed Wide BVHs", HPG
// 2017), and a reference per child. Why this layout:
//  - child boxes live in the parent, so one fetch tests all four and a child is
//    fetched only when the ray enters it;
//  - 64 bytes, 64-aligned: two 32-byte sectors of one L1 line on NVIDIA, one request
//    per thread, no node across two lines, half what full-precision boxes take (and
//    on llvmpipe, whose scattered loads go lane by lane, half the loads a node);
//  - planes are decoded as origin + q * 2^e with q an 8-bit integer, so q * 2^e is
//    exact and the plane is one correctly rounded add, the same on the CPU and every
//    GPU (fused or not); the builder picks each q so that the decoded box contains the
//    child's box (floor / ceil, then checked with that very arithmetic), so boxes stay
//    conservative to the ulp and the watertight test is kept;
//  - one node's four planes of an axis side sit in one uint (child i in bits 8i..8i+7)
//    and decode into one vec4: the slab test is vec4 operations, no shuffles.
// child[i]: an interior child's node index, BVH_LEAF_BIT | first triangle for a leaf
// (its triangles run to the next v0.w == 1), BVH_NO_CHILD for an empty slot (empty
// slots come last, all their q are 0).
PF_STRUCT(GpuWideBvhNode) {
    vec4 origin;   // xyz: the node's box corner; w: uintBitsToFloat(ex | ey << 8 | ez << 16),
                   // the biased exponents (1..254) of the per-axis scale 2^(e - 127)
    uvec4 qxy;     // quantised planes: x lo.x, y hi.x, z lo.y, w hi.y (4 children each)
    uvec4 qz;      // x lo.z, y hi.z, z a leaf child's triangle count (byte i, CPU side), w 0
    uvec4 child;
};

// A material (glTF's metallic-roughness BRDF, docs/materials.md): glass is chosen per
// scattering event with probability (1 - metallic) transmission (tinted by baseColor);
// the rest is the opaque BRDF mix(dielectric, conductor, metallic'), where the
// conductor is GGX with Schlick Fresnel to baseColor and the dielectric a GGX
// specular layer (F0 = layer.rgb, weight layer.w) over Lambertian albedo baseColor.
// Roughness below MATERIAL_SMOOTH_ROUGHNESS is followed as a perfect mirror.
PF_STRUCT(GpuMaterial) {
    vec4 baseColor;  // rgb linear; a the normal texture's scale
    vec4 emission;   // rgb radiance in W/(m^2 sr) (emissiveFactor x strength), w alphaCutoff
    vec4 lobes;      // x metallic, y transmission, z ior, w roughness (glTF; alpha = w^2)
    uvec4 meta;      // x baseColor texture (NO_TEXTURE for none), y MATERIAL_FLAG_* in bits
                     // 0-15, the emissive texture + 1 in bits 16-31 (0: none; MATERIAL_EMISSIVE_TEXTURE),
                     // z metallicRoughness texture (B metallic, G roughness; NO_TEXTURE),
                     // w normal texture (tangent space, linear; NO_TEXTURE)
    vec4 layer;      // rgb dielectric F0 (((ior-1)/(ior+1))^2 x specularColor, <= 1),
                     // w specular weight (KHR_materials_specular; 0: Lambertian)
    vec4 volume;     // rgb Beer-Lambert sigma (1/m) inside a solid glass, w alpha
                     // (baseColorFactor.a; MATERIAL_FLAG_ALPHA_*)
    uvec4 textures;  // x transmissionTexture (R scales lobes.y), y specularTexture (A scales
                     // layer.w), z specularColorTexture (RGB, sRGB decoded, scales layer.rgb),
                     // w 0; NO_TEXTURE for none
};

// Roughness below which specular lobes are treated as perfect mirrors (Material::
// kSmoothRoughness on the host; both must agree).
#define MATERIAL_SMOOTH_ROUGHNESS 0.1

// One light of any kind, all in one table so that one cdf selects by power.
PF_STRUCT(GpuLight) {
    vec4 position;   // point/spot: world position
    vec4 direction;  // spot/directional: unit direction in which light travels
    vec4 radiance;   // triangle: radiance W/(m^2 sr); point/spot: intensity W/sr;
                     // directional: irradiance W/m^2
    vec4 params;     // x selection probability, y cdf (inclusive), z spot cos(outer) or
                     // a directional light's portals' projected area, w spot cos(inner)
    uvec4 meta;      // x LIGHT_*, y triangle index (LIGHT_TRIANGLE) or first portal
                     // (directional), z two-sided (LIGHT_TRIANGLE) or portal count
                     // (directional), w its emission guide ordinal + 1 (0: unguided)
};
// A directional light with portals (render/light_table.h) has params.z = the portals'
// projected area along its direction (its power is irradiance x that), meta.y its first
// GpuLightPortal and meta.z how many; meta.z = 0: it emits over the scene's disc.
// The environment (LIGHT_ENVIRONMENT, at most one, GpuFrame.camera.w its index + 1):
// radiance.rgb its colour x strength (a constant environment's radiance, an image's
// scale), direction.xy cos and sin of its rotation about +y, meta.y, meta.z the
// image's width and height (0: constant; render/environment_map.h has its tables).

// One portal as one directional light sees it (PHOTONFARM_light_portals): the
// parallelogram corner + s edgeU + t edgeV, and its share of the light's portals.
PF_STRUCT(GpuLightPortal) {
    vec4 corner;  // xyz a corner; w the inclusive cdf over the light's portals by projected area
    vec4 edgeU;   // xyz the first edge; w its projected area along the light's direction
    vec4 edgeV;   // xyz the second edge; w unused
};

// A texture in the texel pool; texels are linear RGBA as two packHalf2x16 words.
PF_STRUCT(GpuTexture) {
    uvec4 info;   // x first texel, y width, z height, w: wrapS | wrapT << 8 | TEXTURE_NEAREST |
                  // TEXTURE_SECOND_UV_SET
    vec4 uvRow0;  // KHR_texture_transform: u' = dot(uvRow0.xy, uv) + uvRow0.z
    vec4 uvRow1;  //                        v' = dot(uvRow1.xy, uv) + uvRow1.z
};

#define TEXTURE_NEAREST 0x10000u  // glTF magFilter NEAREST: no bilinear blend
#define TEXTURE_SECOND_UV_SET 0x20000u  // reads its material's second uv set

#define WRAP_REPEAT 0u
#define WRAP_CLAMP 1u
#define WRAP_MIRROR 2u

// Per-pass constants (uniform block BINDING_FRAME).
PF_STRUCT(GpuFrame) {
    mat4 worldFromCamera;  // camera looks down -z, y up (glTF convention)
    vec4 camera;           // x tan(yfov/2), y aspect (w/h), z the light table's total
                           // power (LightTable::totalPower, for MIS light pdfs), w the
                           // environment light's index + 1 (0: none)
    uvec4 image;           // x width, y height, z pass index, w seed
    uvec4 counts;          // x triangles, y lights, z max depth, w BVH nodes
    vec4 sceneBoundsMin;   // xyz, w unused
    vec4 sceneBoundsMax;   // xyz, w = bounding radius
    uvec4 sequence;        // x the eye sample's index within its half of the error
                           // estimate, y that half (0 even, 1 odd): lib/pixel_sequence.glsl
};

// An eye ray in the wavefront queue.
PF_STRUCT(GpuRay) {
    vec4 origin;      // xyz, w unused
    vec4 direction;   // xyz unit, w unused
    vec4 throughput;  // rgb path weight, w unused
    uvec4 meta;       // x radiance slot, y depth, z pixel, w RAY_FLAG_* bits
};

#define RAY_FLAG_GATHER 1u  // a final-gather ray: ends at the first diffuse hit
// A BSDF-sampled ray from a glossy hit that only collects the emission it meets,
// MIS-weighted against light sampling (direction.w = its BSDF pdf, solid angle).
#define RAY_FLAG_EMISSION 2u

// The render passes' sums of one pixel over the passes (render/first_hit_passes.comp):
// the averaged ones over the samples whose camera ray hit, the indices those of the
// sample nearest the pixel's centre.
PF_STRUCT(GpuFirstHitPixel) {
    vec4 normalDepth;   // xyz world shading normal (facing the ray), w camera-space depth
    vec4 positionHits;  // xyz world position, w samples that hit
    vec4 albedo;        // rgb base colour, w samples seen (hit or not)
    vec4 index;         // x squared distance of the kept sample to the pixel centre (pixels),
                        // y its glTF node, z its material (-1: no hit), w the pass + 1 whose
                        // sample has its albedo (render/first_hit_passes.comp)
    vec4 denoisingNormal;  // xyz the shading normal where the albedo is read, w unused
};

// The closest hit of GpuRay i; triangle == NO_HIT when the ray escaped.
PF_STRUCT(GpuHit) {
    float t;
    uint triangle;
    float b1;  // barycentric weight of v1
    float b2;  // barycentric weight of v2
};

// A shadow ray carrying the contribution it adds to `pixel` when unoccluded.
PF_STRUCT(GpuShadowRay) {
    vec4 origin;        // xyz, w = tmax
    vec4 direction;     // xyz unit, w unused
    vec4 contribution;  // rgb
    uvec4 meta;         // x path
};

// Queue lengths and the indirect dispatch arguments derived from them.
PF_STRUCT(GpuQueue) {
    uint rayCount;       // rays in RAYS_IN this bounce
    uint nextRayCount;   // rays appended to RAYS_OUT
    uint shadowCount;    // shadow rays appended this bounce
    uint estimateCount;  // photon-map estimate queries appended this bounce
    uvec4 rayDispatch;       // xyz work groups for the ray passes
    uvec4 shadowDispatch;    // xyz work groups for the shadow pass
    uvec4 estimateDispatch;  // xyz work groups for the estimate passes
};

// Counters a pass raises for the host to report.
PF_STRUCT(GpuStats) {
    uint nonFiniteSamples;  // samples dropped by accumulate for NaN/Inf
    uint raysTraced;        // eye rays intersected (all bounces)
    uint shadowRaysTraced;
    uint truncatedSearches;  // photon-map searches that spent a budget (KNN_MAX_EXAMINED,
                             // KNN_MAX_CELLS or llvmpipe's loop limit) and stopped early
    uint causticEstimatesLit;  // caustic-map estimates that found light: none in a pass,
                               // and "auto" aims only a probe of caustic photons next
    uint estimateQueries;  // photon-map estimate queries shade made (each map reads all)
    uint reserved1, reserved2;  // to 32 bytes, the host's 16-byte alignment
};

PF_SHARED_END

#endif
