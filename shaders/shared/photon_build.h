// Limits and texture units of the photon map builders (worker/photons/*_builder.h),
// shared by their shaders and the C++ that dispatches them (C++/GLSL common subset).
#ifndef PF_SHARED_PHOTON_BUILD_H
#define PF_SHARED_PHOTON_BUILD_H

// grid_scan: values one thread scans serially; a work group scans a block of
// WORKGROUP_SIZE * SCAN_PER_THREAD values.
#define SCAN_PER_THREAD 8u

// bitonic_step with BITONIC_LOCAL: (key, index) pairs one work group sorts in
// shared memory (8 KiB); a power of two, at least 2 * WORKGROUP_SIZE.
#define BITONIC_BLOCK 1024u

// Stencil routing: the planes of the slot framebuffer. Each number is a colour
// attachment, the fragment output location that writes it (stencil_route.frag) and
// the texture unit stencil_collect.comp reads it from.
#define SLOT_POSITION 0   // RGBA32UI: position bits
#define SLOT_POWER 1      // RGBA32UI: power bits
#define SLOT_DIRECTION 2  // RGBA32UI: direction bits (w = flags)
#define SLOT_INDEX 3      // R32UI: photon index + 1, 0 for an empty slot
#define SLOT_PLANES 4

#endif
