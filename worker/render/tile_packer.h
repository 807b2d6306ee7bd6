// Progressive tiles on the GPU: packs the image so far (the renderer's resolved mean,
// linear radiance) into half-float RGB tiles of T×T pixels, measures per tile how much
// it changed since the tile was last taken for sending (both kept on the device), and
// compacts the chosen tiles into wire records (api/tile_set.h) that the
// host reads back in one range. The host reads only the per-tile change array and that
// range; choosing the tiles (selectTiles) is the host's, between the two.
//
//   measure(resolved):  tile_pack → tile_change → read back change[tiles]
//   take(chosen):       tile_compact (records + reference := packed) → read back records
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gl/buffer.h"
#include "gl/compute_program.h"

namespace pf {

struct TileRect {
    uint32_t tx = 0, ty = 0, w = 0, h = 0;
};

class TilePacker {
public:
    // tileSize: even, 8..512 (SettingsError otherwise).
    TilePacker(uint32_t width, uint32_t height, uint32_t tileSize);

    uint32_t width() const { return m_width; }
    uint32_t height() const { return m_height; }
    uint32_t tileSize() const { return m_tileSize; }
    uint32_t tilesX() const { return m_tilesX; }
    uint32_t tileCount() const { return m_tileCount; }
    TileRect rect(uint32_t tile) const;

    // Packs `resolved` (width * height * 3 floats) and returns each tile's change
    // against its reference (tile_change.comp; 0 when its halfs are the same). The
    // reference starts as zeros: a tile never taken has changed unless it is black.
    std::vector<float> measure(const gl::Buffer& resolved);
    // The wire records of `tiles` (in that order) from the last measure(), read back in
    // one range; their reference becomes what was packed.
    std::string take(const std::vector<uint32_t>& tiles);

private:
    void setGeometry(const gl::ComputeProgram& program) const;

    uint32_t m_width, m_height, m_tileSize, m_tilesX, m_tileCount, m_slotWords;
    gl::ComputeProgram m_pack, m_change, m_compact;
    gl::Buffer m_packed, m_reference, m_changes, m_list, m_out;
};

// The tiles to send: every tile in `mustSend` (never delivered, or taken but not
// delivered), and every other tile whose change exceeds `threshold`; at the end of a
// job (final) every tile whose change is above zero, so what was delivered equals the
// final image to half precision.
std::vector<uint32_t> selectTiles(const std::vector<float>& change, const std::vector<uint8_t>& mustSend,
                                  float threshold, bool final);

}  // namespace pf
