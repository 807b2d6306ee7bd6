// Binding points and limits shared by the GLSL passes and the C++ that binds their
// buffers. Change a number here and both sides follow; never write one as a literal.
#ifndef PF_SHARED_BINDINGS_H
#define PF_SHARED_BINDINGS_H

// Uniform blocks.
#define BINDING_FRAME 0

// Scene storage buffers (read-only in every pass).
#define BINDING_TRIANGLES 0
#define BINDING_SHADING 1
#define BINDING_BVH_NODES 2
#define BINDING_MATERIALS 3
#define BINDING_LIGHTS 4
#define BINDING_TEXTURES 5
#define BINDING_TEXELS 6

// Eye-path wavefront buffers.
#define BINDING_RAYS_IN 8
#define BINDING_RAYS_OUT 9
#define BINDING_HITS 10
#define BINDING_SHADOW_RAYS 11
#define BINDING_QUEUE 12
#define BINDING_PASS_RADIANCE 13
#define BINDING_ACCUMULATION 14
#define BINDING_RESOLVED 15
#define BINDING_DISPLAY 16
#define BINDING_STATS 17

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

#define NO_HIT 0xffffffffu
#define NO_TEXTURE 0xffffffffu

#endif
