#include "render/tile_packer.h"

#include "common/error.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"

namespace pf {

TilePacker::TilePacker(uint32_t width, uint32_t height, uint32_t tileSize)
    : m_width(width), m_height(height), m_tileSize(tileSize) {
    if (tileSize < 8 || tileSize > 512 || tileSize % 2 != 0)
        throw SettingsError("TilePacker: the tile size must be even and 8..512, not " + std::to_string(tileSize));
    if (width == 0 || height == 0) throw SettingsError("TilePacker: empty image");
    m_tilesX = (width + tileSize - 1) / tileSize;
    m_tileCount = m_tilesX * ((height + tileSize - 1) / tileSize);
    m_slotWords = tileSize * tileSize * 3 / 2;
    m_pack = gl::ComputeProgram("render/tile_pack.comp");
    m_change = gl::ComputeProgram("render/tile_change.comp");
    m_compact = gl::ComputeProgram("render/tile_compact.comp");
    const size_t slots = size_t(m_tileCount) * m_slotWords * sizeof(uint32_t);
    m_packed = gl::Buffer(slots);
    m_reference = gl::Buffer(slots);
    m_reference.clear();
    m_changes = gl::Buffer(size_t(m_tileCount) * sizeof(float));
    m_list = gl::Buffer(size_t(m_tileCount) * 2 * sizeof(uint32_t));
    m_out = gl::Buffer(slots + size_t(m_tileCount) * 4 * sizeof(uint32_t));
}

TileRect TilePacker::rect(uint32_t tile) const {
    const uint32_t tx = tile % m_tilesX, ty = tile / m_tilesX;
    return {tx, ty, std::min(m_tileSize, m_width - tx * m_tileSize), std::min(m_tileSize, m_height - ty * m_tileSize)};
}

void TilePacker::setGeometry(const gl::ComputeProgram& program) const {
    program.set("u_width", m_width);
    program.set("u_height", m_height);
    program.set("u_tileSize", m_tileSize);
    program.set("u_tilesX", m_tilesX);
    program.set("u_tileCount", m_tileCount);
}

std::vector<float> TilePacker::measure(const gl::Buffer& resolved) {
    resolved.bindStorage(BINDING_RESOLVED);
    m_packed.bindStorage(BINDING_TILE_PACKED);
    m_reference.bindStorage(BINDING_TILE_REFERENCE);
    m_changes.bindStorage(BINDING_TILE_CHANGE);
    setGeometry(m_pack);
    gl::dispatch("tiles: pack", m_pack, uint64_t(m_tileCount) * m_slotWords);
    setGeometry(m_change);
    gl::dispatch("tiles: change", m_change, uint64_t(m_tileCount) * WORKGROUP_SIZE);
    return m_changes.download<float>(m_tileCount);
}

std::string TilePacker::take(const std::vector<uint32_t>& tiles) {
    if (tiles.empty()) return {};
    std::vector<uint32_t> list;
    list.reserve(tiles.size() * 2);
    size_t words = 0;
    for (uint32_t t : tiles) {
        if (t >= m_tileCount) throw SettingsError("TilePacker::take(): no tile " + std::to_string(t));
        const TileRect r = rect(t);
        list.push_back(t);
        list.push_back(uint32_t(words));
        words += 4 + (size_t(r.w) * r.h * 3 + 1) / 2;
    }
    m_list.upload(list.data(), list.size() * sizeof(uint32_t));
    m_packed.bindStorage(BINDING_TILE_PACKED);
    m_reference.bindStorage(BINDING_TILE_REFERENCE);
    m_list.bindStorage(BINDING_TILE_LIST);
    m_out.bindStorage(BINDING_TILE_OUT);
    setGeometry(m_compact);
    m_compact.set("u_listCount", uint32_t(tiles.size()));
    gl::dispatch("tiles: compact", m_compact, uint64_t(tiles.size()) * (4 + m_slotWords));
    std::string bytes(words * sizeof(uint32_t), '\0');
    m_out.download(bytes.data(), bytes.size());
    return bytes;
}

std::vector<uint32_t> selectTiles(const std::vector<float>& change, const std::vector<uint8_t>& mustSend,
                                  float threshold, bool final) {
    std::vector<uint32_t> out;
    for (uint32_t t = 0; t < change.size(); ++t) {
        const bool must = t < mustSend.size() && mustSend[t];
        if (must || (final ? change[t] > 0.0f : change[t] > threshold)) out.push_back(t);
    }
    return out;
}

}  // namespace pf
