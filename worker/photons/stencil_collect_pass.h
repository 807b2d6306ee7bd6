// Binds and dispatches shaders/photons/stencil_collect.comp: the routed slots into
// the common map layout, with power compensated for dropped photons (stencil
// build, step 3).
#pragma once

#include "gl/compute_program.h"
#include "photons/photon_map_builder.h"
#include "photons/stencil_slots.h"

namespace pf {

class StencilCollectPass {
public:
    StencilCollectPass();

    // Reads out.cellTotal and the slots; writes out.photons, cellStart, cellCount and
    // the stored/dropped counts of out.grid (which must be zero on entry).
    void run(const StencilSlots& slots, const StencilLayout& layout, PhotonMap& out);

private:
    gl::ComputeProgram m_program;
};

}  // namespace pf
