// Binding points and limits shared by the GLSL passes and the C++ that binds their
// buffers. Change a number here and both sides follow; never write one as a literal.
#ifndef PF_SHARED_BINDINGS_H
#define PF_SHARED_BINDINGS_H

// Uniform blocks.
#define BINDING_FRAME 0

// Storage bindings 0-7 are free: the scene's arrays are buffer textures (below).

// Texture units of the scene's arrays, read as usamplerBuffer (lib/scene_buffers.glsl
// says why). Units 0..3 are the photon stencil builder's (shared/photon_build.h).
#define TEXUNIT_TRIANGLES 8
#define TEXUNIT_BVH_NODES 9
#define TEXUNIT_SHADING 10
#define TEXUNIT_VERTICES 11
#define TEXUNIT_MATERIALS 15      // RGBA32UI, GpuMaterial in 7 texels
#define TEXUNIT_LIGHTS 16         // RGBA32UI, GpuLight in 5 texels
#define TEXUNIT_TEXTURES 17       // RGBA32UI, GpuTexture in 3 texels
#define TEXUNIT_TEXELS 18         // RG32UI, the texel pool (two packHalf2x16 words each)
#define TEXUNIT_LIGHT_PORTALS 19  // RGBA32UI, GpuLightPortal in 3 texels (photon emission)
#define TEXUNIT_ENVIRONMENT 20    // RGBA32F, the environment image's texels (rgb, a unused)
#define TEXUNIT_ENVIRONMENT_CDF 21  // R32F, its marginal cdf, then each row's (render/environment_map.h)

// Texture units of a photon map as the estimate reads it (lib/photon_grid.glsl).
#define TEXUNIT_CELL_START 12     // R32UI, uint per cell
#define TEXUNIT_CELL_COUNT 13     // R32UI, uint per cell
#define TEXUNIT_GRID_PHOTONS 14   // RGBA32UI, GpuPhoton in 3 texels

// Eye-path wavefront buffers.
#define BINDING_RAYS_IN 8
#define BINDING_RAYS_OUT 9
#define BINDING_HITS 10
#define BINDING_SHADOW_RAYS 11
#define BINDING_QUEUE 12
#define BINDING_PASS_RADIANCE 13
#define BINDING_ACCUMULATION 14       // the sum this pass adds to (even or odd)
#define BINDING_ACCUMULATION_ODD 18   // resolve reads both sums
#define BINDING_RESOLVED 15
#define BINDING_DISPLAY 16
#define BINDING_STATS 17

// Progressive tiles (worker/render/tile_packer.cpp; the mean is read from RESOLVED).
#define BINDING_TILE_PACKED 26      // half RGB per tile slot, as packed this time
#define BINDING_TILE_REFERENCE 27   // the same, as last taken for sending
#define BINDING_TILE_CHANGE 28      // float per tile
#define BINDING_TILE_LIST 29        // (tile, output word offset) pairs to compact
#define BINDING_TILE_OUT 30         // the compacted wire records

// Photon map (shared/photon_types.h).
#define BINDING_PHOTONS 40          // photons as traced (input of a builder)
#define BINDING_PHOTON_GRID 41      // GpuPhotonGrid
#define BINDING_CELL_START 42       // uint per cell (builders; the estimate reads a texture)
#define BINDING_CELL_COUNT 43       // uint per cell (the same)
#define BINDING_GRID_PHOTONS 44     // photons in cell order (output of a builder; the same)
#define BINDING_BUILD_SCRATCH0 45   // builder-private
#define BINDING_BUILD_SCRATCH1 46
#define BINDING_BUILD_SCRATCH2 47

// Photon tracing (worker/photons/photon_tracer.cpp).
#define BINDING_PHOTON_COUNTERS 48
#define BINDING_CAUSTIC_PHOTONS 49
#define BINDING_GLOBAL_PHOTONS 50
#define BINDING_ESTIMATE_QUERIES 51
#define BINDING_SPPM_PIXELS 52       // GpuSppmPixel per (map, slot layer, pixel)
#define BINDING_SPPM_RADII 53        // uint histogram of SPPM radii, SPPM_RADIUS_BINS per map

// Photons where the camera looks (worker/photons/emission_guide.h, shared/emission_guide.h).
#define BINDING_GUIDE_TABLE 54       // vec2 (cdf, density) per guide cell
#define BINDING_GUIDE_COUNTS 55      // uint useful stores per guide cell, this pass
#define BINDING_GUIDE_LEARNED 56     // float usefulness per guide cell, all passes
#define BINDING_VIEW_OCCUPANCY 57    // uint side bits per voxel that eye queries read
#define BINDING_GUIDE_STATS 58       // uint counters (GUIDE_STAT_*)
#define BINDING_LIGHT_VERTICES 59    // GpuLightVertexCount, then GpuLightVertex[]
#define BINDING_CAMERA_SPLAT 60      // uint CAMERA_SPLAT_WORDS a pixel (lib/camera_connection.glsl)
#define CAMERA_SPLAT_WORDS 6u        // a pixel's fixed-point sums: (low, high) for r, g, b

// Render passes at the eye ray's first hit (render/first_hit_passes.comp, only when asked).
#define BINDING_FIRST_HIT_PIXELS 61  // GpuFirstHitPixel per pixel of the band
#define BINDING_TRIANGLE_NODES 62    // uint glTF node per triangle slot (objectIndex only)

// Bins of the SPPM radius histogram: bin b counts queries whose radius R, relative to
// the seeding search's limit R_max, lies in (2^-(b+1)/4, 2^-b/4] (quarter octaves; the
// last bin takes everything smaller). The host sizes the next pass's grid cells from it.
#define SPPM_RADIUS_BINS 48

// Largest k of a k-nearest-neighbour query (its arrays live in registers).
#define KNN_MAX_K 64
// What one photon-map walk may spend before it gives up and reports truncation: grid
// cells visited and photons read (lib/knn.glsl's KNN_MAX_CELLS and KNN_MAX_EXAMINED,
// which a variant may lower). The host sizes SPPM's cells so that the fewest queries
// need more (render/sppm_cell_size.h).
#define KNN_DEFAULT_MAX_CELLS 16384
#define KNN_DEFAULT_MAX_EXAMINED 16384
// A query with a normal takes no photon that lies more than KNN_SURFACE_SLAB x the
// search radius behind its tangent plane: the floor beneath a table top or a sheet
// (lib/knn.glsl's photonOnQuerySurface). Photons in front of it still count, but for
// those at or beyond a wall beside the query (GATHER_WALLS below: inner corners and thin
// walls, with the disc's area cut to match). A
// test that also refused another surface's photons where the query lies behind that
// surface (the sunlit outside of a thin wall; tried with side bits and with 12-bit
// octahedral normals in position.w) made the Cornell box 0.2 % darker and its relMSE
// 5 % worse at 16 passes: at the blocks' convex edges the neighbouring face's photons
// had filled the part of the disc beyond the edge, and without them the disc's area
// is too large. (Convex edges are where the walls below find nothing.)
#define KNN_SURFACE_SLAB 0.5
// Walls beside a query (lib/gather_walls.glsl): shade traces GATHER_WALLS short rays
// along the query's tangent plane, as far as the pass's widest gather radius, and a
// surface they meet that stands across the plane (|cos| to the query's normal below
// GATHER_WALL_PARALLEL) becomes a wall: no photon at or beyond its plane counts, and
// the estimate divides by the part of its disc before the walls (exact: the disc
// clipped by half-planes), never less than GATHER_WALL_LEAST_FRACTION of it. A
// wall's plane sits GATHER_WALL_MARGIN x that radius nearer the query than the surface
// met, so that the wall's own photons lie beyond it.
#define GATHER_WALLS 4
#define GATHER_WALL_PARALLEL 0.9
#define GATHER_WALL_LEAST_FRACTION 0.02
#define GATHER_WALL_MARGIN 1e-3
// The rays run this x the radius above the query's plane (lib/gather_radius.glsl).
#define GATHER_WALL_LIFT 0.1

// Buffers private to test shaders.
#define BINDING_TEST_IN 24
#define BINDING_TEST_OUT 25

// Threads per work group of every 1-D pass. 64 keeps llvmpipe's SIMD lanes busy
// and is two warps / one wavefront on real GPUs.
#define WORKGROUP_SIZE 64

// Work groups per row of a 1-D dispatch; larger counts wrap into gl_NumWorkGroups.y,
// since only 65535 groups per dimension are guaranteed.
#define MAX_GROUPS_X 65535

// BVH traversal stack depth; the builder caps tree depth below it, so it cannot
// overflow (see worker/bvh/bvh_builder.cpp).
#define BVH_STACK_SIZE 64
#define BVH_MAX_DEPTH 60

// The wide BVH (GpuWideBvhNode): children per node and the child reference codes.
// Its traversal pushes up to BVH_WIDTH - 1 entries a node; worker/bvh/bvh_wide.cpp
// collapses so that no ray can need more than BVH_STACK_SIZE.
#define BVH_WIDTH 4
#define BVH_LEAF_BIT 0x80000000u
#define BVH_NO_CHILD 0xffffffffu

#define NO_HIT 0xffffffffu
#define NO_TEXTURE 0xffffffffu

#endif
