// One-dimensional work over a 2-D grid of work groups (worker/gl/dispatch.cpp):
// counts beyond 65535 groups wrap into gl_NumWorkGroups.y.
#ifndef PF_LIB_DISPATCH_GLSL
#define PF_LIB_DISPATCH_GLSL

#include "shared/bindings.h"

uint globalIndex() {
    return gl_GlobalInvocationID.y * (gl_NumWorkGroups.x * WORKGROUP_SIZE) + gl_GlobalInvocationID.x;
}

// Indirect-dispatch arguments for `threads` invocations, the GLSL twin of groupsFor().
uvec4 groupsFor(uint threads) {
    uint groups = (threads + WORKGROUP_SIZE - 1u) / WORKGROUP_SIZE;
    if (groups == 0u) return uvec4(0u, 1u, 1u, 0u);
    uint x = min(groups, uint(MAX_GROUPS_X));
    return uvec4(x, (groups + x - 1u) / x, 1u, 0u);
}

#endif
