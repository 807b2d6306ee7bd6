// The slot framebuffer of stencil routing (Purcell et al. 2003, §2.2.2): every grid
// cell owns a block of side x side pixels, one photon slot per pixel, blocks laid
// out cell-major over rows of blocksPerRow. Slot s of cell c is the pixel
// (bx * side + s % side, by * side + s / side), bx = c % blocksPerRow,
// by = c / blocksPerRow. Colour attachments (integer, so photon bits pass through
// unchanged: NaN payloads and the flag bits in direction.w, which are denormals as
// floats, would not survive a float target everywhere) hold the routed photon; a
// stencil attachment does the routing.
#pragma once

#include <cstdint>

#include "gl/framebuffer.h"
#include "gl/texture.h"
#include "shared/photon_build.h"

namespace pf {

struct StencilLayout {
    uint32_t side = 0;          // pixels per block edge
    uint32_t slots = 0;         // side * side photons a cell at most
    uint32_t cells = 0;
    uint32_t blocksPerRow = 0;
    uint32_t rows = 0;
    int width = 0, height = 0;  // pixels used
};

// Slots of all cells together at most: 2^26 slots take 6.25 GiB (52 bytes of
// framebuffer and 48 of photon each), 2^22 cells of 16 slots.
inline constexpr uint64_t kMaxStencilSlots = uint64_t(1) << 26;
// The stencil holds slot numbers 0 .. side^2 - 1 and one more value, in 8 bits.
inline constexpr uint32_t kMaxStencilSide = 15;

// A nearly square layout of `cells` blocks within maxSize x maxSize pixels. Raises
// SettingsError when the cells do not fit the framebuffer or kMaxStencilSlots.
StencilLayout stencilLayout(uint32_t cells, uint32_t side, int maxSize);

class StencilSlots {
public:
    // Colour attachment, fragment output location and texture unit of each plane
    // (shared/photon_build.h).
    static constexpr int kPosition = SLOT_POSITION;
    static constexpr int kPower = SLOT_POWER;
    static constexpr int kDirection = SLOT_DIRECTION;
    static constexpr int kIndex = SLOT_INDEX;
    static constexpr int kPlanes = SLOT_PLANES;

    // Grows the textures to cover `layout` (they are never shrunk).
    void ensure(const StencilLayout& layout);

    gl::Framebuffer& framebuffer() { return m_framebuffer; }
    // Binds the colour planes to texture units kPosition .. kIndex.
    void bindPlanes() const;

private:
    gl::Texture m_planes[kPlanes];
    gl::Texture m_stencil;
    gl::Framebuffer m_framebuffer;
    int m_width = 0, m_height = 0;
};

}  // namespace pf
