// The worker's progressive tiles for one lease (POST /api/v1/leases/{id}/tiles): after
// a pass, when the preview interval has passed, the tiles that changed (TilePacker on
// the GPU) go to the server in one tile set (api/tile_set.h). Every tile is sent at
// least once, and again at the end of the job when it changed at all, so the tiles
// delivered add up to the final image. A refused upload (429, the server away) puts
// its tiles back on the must-send list and is not retried: the next pass sends the
// newest state of those tiles, never a backlog.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "api/client/server_client.h"
#include "common/clock.h"
#include "render/tile_packer.h"

namespace pf {
class Renderer;
}

namespace pf::service {

struct TileOptions {
    uint32_t tileSize = 64;
    float threshold = 0.01f;     // mean relative change below which a tile is skipped
    double everySeconds = 0.5;   // the worker's preview interval
};

class TileSender {
public:
    // clock: the preview interval and the waits for the last tiles (common/backoff.h).
    TileSender(uint32_t width, uint32_t height, const TileOptions& options, const Clock& clock);

    // Sends the changed tiles when due (or, with final, every tile not yet delivered
    // as it is now, retried through 429s and the server being away). Returns the HTTP
    // status of the upload, 0 when none was made or the server did not answer.
    int afterPass(Renderer& renderer, api::WorkerApi& client, const std::string& leaseId, int pass, bool final);

    uint64_t tilesSent() const { return m_tilesSent; }

private:
    int send(Renderer& renderer, api::WorkerApi& client, const std::string& leaseId, int pass, bool final,
             double* retryAfterSeconds);

    TileOptions m_options;
    const Clock& m_clock;
    TilePacker m_packer;
    std::vector<uint8_t> m_mustSend;  // 1: never delivered, or taken but not delivered
    int64_t m_nextMs;  // the next pass that may send, on m_clock
    uint64_t m_tilesSent = 0;
};

}  // namespace pf::service
