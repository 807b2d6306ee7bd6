// Stencil build, step 1 (vertex stage): one triangle that covers the viewport, so
// that stencil_init.frag runs once per slot pixel. No inputs; no outputs besides
// gl_Position (Purcell et al. 2003, §2.2.2: the stencil is set up before routing).
// Limits: draw exactly 3 vertices.
void main() {
    vec2 corner = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    gl_Position = vec4(corner, 0.0, 1.0);
}
