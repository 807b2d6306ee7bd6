// Stencil build, step 2 (vertex stage): each photon (gl_VertexID) becomes a point of
// side u_side pixels placed exactly over its cell's block of slots (layout in
// worker/photons/stencil_slots.h); the stencil test then lets one pixel of the block
// take it (Purcell et al. 2003, §2.2.2: "a vertex program ... routes photons to
// their grid cells").
// In:  BINDING_PHOTONS (GpuPhoton by gl_VertexID), BINDING_PHOTON_GRID.
// Out: gl_Position, gl_PointSize; the photon's bits and index + 1, flat, to
//      stencil_route.frag.
// Limits: needs storage buffers in the vertex stage (GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS
// > 0) and points of u_side pixels.
#include "shared/bindings.h"
#include "lib/photon_cell.glsl"

layout(std430, binding = BINDING_PHOTONS) readonly buffer Photons { GpuPhoton photons[]; };
layout(std430, binding = BINDING_PHOTON_GRID) readonly buffer Grid { GpuPhotonGrid grid; };

uniform uint u_side;
uniform uint u_blocksPerRow;
uniform float u_width;   // framebuffer viewport, pixels
uniform float u_height;

flat out uvec4 v_position;
flat out uvec4 v_power;
flat out uvec4 v_direction;
flat out uint v_index;

void main() {
    GpuPhoton photon = photons[gl_VertexID];
    uint key = photonKeyOf(grid, photon.position.xyz);
    vec2 block = vec2(float(key % u_blocksPerRow), float(key / u_blocksPerRow));
    // The block's centre in pixels, then in normalised device coordinates.
    vec2 centre = (block + 0.5) * float(u_side);
    gl_Position = vec4(centre / vec2(u_width, u_height) * 2.0 - 1.0, 0.0, 1.0);
    gl_PointSize = float(u_side);
    v_position = floatBitsToUint(photon.position);
    v_power = floatBitsToUint(photon.power);
    v_direction = floatBitsToUint(photon.direction);
    v_index = uint(gl_VertexID) + 1u;
}
