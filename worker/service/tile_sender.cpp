#include "service/tile_sender.h"

#include <algorithm>

#include "api/tile_set.h"
#include "common/backoff.h"
#include "common/log.h"
#include "render/renderer.h"

namespace pf::service {
namespace {

// The wait a 429 asks for: the error's details.retryAfterMs, else Retry-After (s).
double retryAfter(const api::Reply& r) {
    const nlohmann::json j = r.json();
    if (j.is_object() && j.contains("error") && j["error"].is_object()) {
        const auto& d = j["error"].value("details", nlohmann::json());
        if (d.is_object() && d.contains("retryAfterMs") && d["retryAfterMs"].is_number())
            return std::max(0.0, d["retryAfterMs"].get<double>() / 1000.0);
    }
    return r.retryAfter.empty() ? 1.0 : std::max(0.0, std::atof(r.retryAfter.c_str()));
}

constexpr int kNothingToSend = -1;

}  // namespace

TileSender::TileSender(uint32_t width, uint32_t height, const TileOptions& options, const Clock& clock)
    : m_options(options),
      m_clock(clock),
      m_packer(width, height, options.tileSize),
      m_mustSend(m_packer.tileCount(), 1),
      m_nextMs(clock.nowMs()) {}

int TileSender::send(Renderer& renderer, api::WorkerApi& client, const std::string& leaseId, int pass, bool final,
                     double* retryAfterSeconds) {
    const std::vector<float> change = m_packer.measure(renderer.resolvedMean());
    const std::vector<uint32_t> tiles = selectTiles(change, m_mustSend, m_options.threshold, final);
    if (tiles.empty()) return kNothingToSend;
    api::TileSetHeader header{m_packer.width(), m_packer.height(), m_packer.tileSize(), uint32_t(pass),
                         uint32_t(tiles.size()), 0};
    std::string body = api::encodeTileHeader(header);
    body += m_packer.take(tiles);  // from here these tiles' reference is what is sent
    const api::Reply r = client.postTiles(leaseId, body);
    const bool delivered = r.status == 204;
    for (uint32_t t : tiles) m_mustSend[t] = delivered ? 0 : 1;
    if (delivered) m_tilesSent += tiles.size();
    if (r.status == 429 && retryAfterSeconds) *retryAfterSeconds = retryAfter(r);
    if (!delivered && r.status != 429)
        log::warn("worker: tiles not delivered (" + (r.status ? "HTTP " + std::to_string(r.status) : "no answer") +
                  ")");
    return r.status;
}

int TileSender::afterPass(Renderer& renderer, api::WorkerApi& client, const std::string& leaseId, int pass,
                          bool final) {
    if (!final && m_clock.nowMs() < m_nextMs) return 0;
    double wait = m_options.everySeconds;
    int status = send(renderer, client, leaseId, pass, final, &wait);
    // The last tiles must arrive: wait out the rate limit, and the server being away
    // (no answer, 5xx) with the back-off doubling from 250 ms to 5 s, as the result
    // upload does; a 429 waits what it asks for (at most 5 s).
    Backoff backoff(m_clock, {250, 5000});
    for (int attempt = 0; final && (status == 429 || status == 0 || status >= 500) && attempt < 12; ++attempt) {
        if (status != 429) wait = double(backoff.nextMs()) / 1000.0;
        backoff.grow();
        m_clock.sleepMs(int64_t(std::min(wait, 5.0) * 1000) + 10);
        status = send(renderer, client, leaseId, pass, final, &wait);
    }
    if (status == 429) wait = std::max(wait, m_options.everySeconds);
    m_nextMs = m_clock.nowMs() + int64_t(wait * 1000);
    return status == kNothingToSend ? 0 : status;
}

}  // namespace pf::service
