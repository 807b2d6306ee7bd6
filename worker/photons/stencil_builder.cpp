#include "photons/stencil_builder.h"

#include <string>

#include "common/check.h"
#include "common/error.h"
#include "gl/draw.h"
#include "gl/framebuffer.h"
#include "photons/grow_buffer.h"

namespace pf {

StencilBuilder::StencilBuilder(uint32_t side)
    : m_side(side), m_maxSize(gl::Framebuffer::maxSize()), m_tally(false) {
    if (side < 1 || side > kMaxStencilSide)
        throw SettingsError("StencilBuilder: slot side " + std::to_string(side) + " outside 1.." +
                            std::to_string(kMaxStencilSide));
    if (float(side) > gl::maxPointSize())
        throw SettingsError("StencilBuilder: slot side " + std::to_string(side) +
                            " exceeds the largest point size, " + std::to_string(gl::maxPointSize()));
}

void StencilBuilder::build(const gl::Buffer& photons, uint32_t count, const gpu::GpuPhotonGrid& grid,
                           PhotonMap& out) {
    PF_CHECK_LE(size_t(count) * sizeof(gpu::GpuPhoton), photons.size());
    const StencilLayout layout = stencilLayout(grid.dims.w, m_side, m_maxSize);
    preparePhotonMap(out, grid, uint64_t(layout.cells) * layout.slots);
    growBuffer(out.cellTotal, size_t(layout.cells) * sizeof(uint32_t));

    out.info = grid;
    out.info.counts = glm::uvec4(count, 0, 0, layout.slots);
    out.grid.uploadValue(out.info);

    m_tally.run(photons, count, out.grid, out.cellTotal, nullptr);
    m_slots.ensure(layout);
    m_init.run(m_slots, layout);
    m_route.run(photons, count, out.grid, m_slots, layout);
    m_collect.run(m_slots, layout, out);
    out.info = out.grid.downloadOne<gpu::GpuPhotonGrid>();
}

}  // namespace pf
