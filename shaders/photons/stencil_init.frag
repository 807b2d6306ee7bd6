// Stencil build, step 1 (fragment stage): the stencil value of every slot pixel,
// slots - 1 - s for slot s of its block (s = (y % side) * side + x % side), one bit
// plane per draw: the C++ (stencil_init_pass.cpp) clears the stencil to 0, then per
// bit u_bit draws with write mask 1 << u_bit and GL_REPLACE of ref 0xff, and this
// shader discards the pixels whose value has that bit clear. With the routing rule
// of stencil_route (test GL_EQUAL slots - 1, GL_INCR always) photon k of a cell then
// lands in slot k (Purcell et al. 2003, §2.2.2). Pure raster; no shader stencil
// export is needed, which NVIDIA lacks.
// In: gl_FragCoord; uniforms u_side, u_bit. Out: stencil only (colour writes off).
// Limits: side <= 15, so values fit the 8-bit stencil (at most 8 draws).
uniform uint u_side;
uniform uint u_bit;

void main() {
    uvec2 p = uvec2(gl_FragCoord.xy);
    uint slot = (p.y % u_side) * u_side + p.x % u_side;
    uint value = u_side * u_side - 1u - slot;
    if (((value >> u_bit) & 1u) == 0u) discard;
}
