// The latest version of each progressive tile of a job, beside the database:
//   jobs/<job id>/tiles/<tx>_<ty>.tile   u32 version  u32 pass  u32 tileSize, then the
//                                        tile's wire record (api/tile_set.h)
// written atomically (FileStore::writeAtomic), so they go with the job's folder when
// the job is deleted. A job's tile version counts its accepted uploads; the index of
// which tile has which version is kept in memory and rebuilt from the files after a
// restart. A new tile size (another worker resumed the job) replaces every tile.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "api/tile_set.h"
#include "store/file_store.h"

namespace pf::server {

class TileStore {
public:
    explicit TileStore(const FileStore& files) : m_files(files) {}

    // Stores checked records under the job's next version and calls announce(version)
    // before another upload of the job can take the next one, so announcements are in
    // version order. Returns the version.
    uint32_t put(const std::string& jobId, const api::TileSetHeader& header,
                 const std::vector<api::TileRecord>& records, const std::function<void(uint32_t)>& announce);
    // Every tile newer than `since` as one tile set of a width × height image whose
    // header carries the job's latest version and the newest pass among the tiles.
    std::string since(const std::string& jobId, uint32_t width, uint32_t height, uint32_t since);
    void forget(const std::string& jobId);  // after the job's folder was removed

private:
    struct Entry {
        uint32_t version = 0, pass = 0;
    };
    struct JobTiles {
        std::mutex mutex;
        bool loaded = false;
        uint32_t version = 0, tileSize = 0;
        std::map<std::pair<uint32_t, uint32_t>, Entry> tiles;
    };
    std::shared_ptr<JobTiles> job(const std::string& jobId);
    std::filesystem::path folder(const std::string& jobId) const;
    void load(const std::string& jobId, JobTiles& tiles) const;

    const FileStore& m_files;
    std::mutex m_mutex;
    std::map<std::string, std::shared_ptr<JobTiles>> m_jobs;
};

}  // namespace pf::server
