#include "store/tile_store.h"

#include <algorithm>

#include "common/log.h"
#include "store/database.h"
#include "store/ids.h"

namespace pf::server {
namespace {

constexpr size_t kFileHeaderBytes = 12;  // version, pass, tileSize

std::string tileName(uint32_t tx, uint32_t ty) { return std::to_string(tx) + "_" + std::to_string(ty) + ".tile"; }

}  // namespace

std::filesystem::path TileStore::folder(const std::string& jobId) const {
    if (!isJobId(jobId)) throw StoreError("TileStore: refused id '" + jobId.substr(0, 80) + "'");
    return m_files.root() / "jobs" / jobId / "tiles";
}

std::shared_ptr<TileStore::JobTiles> TileStore::job(const std::string& jobId) {
    std::lock_guard lock(m_mutex);
    auto& slot = m_jobs[jobId];
    if (!slot) slot = std::make_shared<JobTiles>();
    return slot;
}

void TileStore::forget(const std::string& jobId) {
    std::lock_guard lock(m_mutex);
    m_jobs.erase(jobId);
}

void TileStore::load(const std::string& jobId, JobTiles& tiles) const {
    tiles.loaded = true;
    std::error_code ec;
    for (const auto& f : std::filesystem::directory_iterator(folder(jobId), ec)) {
        if (f.path().extension() != ".tile") continue;
        const auto bytes = m_files.read(f.path());
        if (!bytes || bytes->size() < kFileHeaderBytes + api::kTileRecordHeaderBytes) continue;
        const uint32_t version = api::getU32(*bytes, 0), pass = api::getU32(*bytes, 4);
        tiles.tileSize = api::getU32(*bytes, 8);
        const uint32_t tx = api::getU32(*bytes, kFileHeaderBytes), ty = api::getU32(*bytes, kFileHeaderBytes + 4);
        tiles.tiles[{tx, ty}] = {version, pass};
        tiles.version = std::max(tiles.version, version);
    }
}

uint32_t TileStore::put(const std::string& jobId, const api::TileSetHeader& header,
                        const std::vector<api::TileRecord>& records, const std::function<void(uint32_t)>& announce) {
    const auto tiles = job(jobId);
    std::lock_guard lock(tiles->mutex);
    if (!tiles->loaded) load(jobId, *tiles);
    const std::filesystem::path dir = folder(jobId);
    if (tiles->tileSize != header.tileSize && !tiles->tiles.empty()) {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
        tiles->tiles.clear();
    }
    tiles->tileSize = header.tileSize;
    const uint32_t version = tiles->version + 1;
    // Each tile is written whole or not at all; when the disk refuses one, those written
    // before it keep this version (no later upload reuses it) and nothing is announced.
    for (const auto& r : records) {
        std::string file;
        for (uint32_t v : {version, header.pass, header.tileSize}) api::putU32(file, v);
        file += api::encodeTileRecordHeader(r.tx, r.ty, r.w, r.h);
        file.append(r.data);
        m_files.writeAtomic(dir / tileName(r.tx, r.ty), file);
        tiles->tiles[{r.tx, r.ty}] = {version, header.pass};
        tiles->version = version;
    }
    announce(version);
    return version;
}

std::string TileStore::since(const std::string& jobId, uint32_t width, uint32_t height, uint32_t since) {
    const auto tiles = job(jobId);
    std::lock_guard lock(tiles->mutex);
    if (!tiles->loaded) load(jobId, *tiles);
    const std::filesystem::path dir = folder(jobId);
    std::string body;
    uint32_t count = 0, pass = 0;
    for (const auto& [key, entry] : tiles->tiles) {
        if (entry.version <= since) continue;
        const auto bytes = m_files.read(dir / tileName(key.first, key.second));
        if (!bytes || bytes->size() < kFileHeaderBytes + api::kTileRecordHeaderBytes) {
            log::warn("server: tile " + tileName(key.first, key.second) + " of job " + jobId + " is unreadable");
            continue;
        }
        body.append(*bytes, kFileHeaderBytes);
        pass = std::max(pass, entry.pass);
        ++count;
    }
    return api::encodeTileHeader({width, height, tiles->tileSize, pass, count, tiles->version}) + body;
}

}  // namespace pf::server
