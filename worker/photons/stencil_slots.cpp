#include "photons/stencil_slots.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/check.h"
#include "common/error.h"

namespace pf {

StencilLayout stencilLayout(uint32_t cells, uint32_t side, int maxSize) {
    PF_CHECK(side >= 1 && side <= kMaxStencilSide);
    StencilLayout l;
    l.side = side;
    l.slots = side * side;
    l.cells = cells;
    const uint64_t slots = uint64_t(cells) * l.slots;
    if (slots > kMaxStencilSlots)
        throw SettingsError("stencilLayout(): " + std::to_string(cells) + " cells x " +
                            std::to_string(l.slots) + " slots exceed the stencil builder's " +
                            std::to_string(kMaxStencilSlots) +
                            " slots; use fewer cells or the 'counting' builder");
    const uint32_t perRowMax = uint32_t(std::max(maxSize, 0)) / side;
    const uint32_t square = uint32_t(std::ceil(std::sqrt(double(std::max(cells, 1u)))));
    l.blocksPerRow = std::max(1u, std::min(square, perRowMax));
    l.rows = (std::max(cells, 1u) + l.blocksPerRow - 1) / l.blocksPerRow;
    if (perRowMax == 0 || uint64_t(l.rows) * side > uint64_t(maxSize))
        throw SettingsError("stencilLayout(): " + std::to_string(cells) + " cells of " +
                            std::to_string(side) + "x" + std::to_string(side) +
                            " pixels do not fit a " + std::to_string(maxSize) + "^2 framebuffer; "
                            "use fewer cells or the 'counting' builder");
    l.width = int(l.blocksPerRow * side);
    l.height = int(l.rows * side);
    return l;
}

void StencilSlots::ensure(const StencilLayout& layout) {
    if (layout.width <= m_width && layout.height <= m_height) return;
    m_width = std::max(m_width, layout.width);
    m_height = std::max(m_height, layout.height);
    m_framebuffer = gl::Framebuffer();
    for (int plane = 0; plane < kPlanes; ++plane) {
        m_planes[plane] = gl::Texture(plane == kIndex ? GL_R32UI : GL_RGBA32UI, m_width, m_height);
        m_framebuffer.attachColor(plane, m_planes[plane]);
    }
    m_stencil = gl::Texture(GL_STENCIL_INDEX8, m_width, m_height);
    m_framebuffer.attachStencil(m_stencil);
    m_framebuffer.finish(kPlanes, "StencilSlots::ensure()");
}

void StencilSlots::bindPlanes() const {
    for (int plane = 0; plane < kPlanes; ++plane) m_planes[plane].bindUnit(GLuint(plane));
}

}  // namespace pf
