// The renderer's Checkpoint in the checkpoint wire format (api/checkpoint.h): what the
// worker uploads now and then and restores from when a lease resumes a job. SPPM's
// per-pixel statistics travel with the sums (version 3), so a resumed job keeps its
// radii; the wire format leaves them out of very large checkpoints.
#pragma once

#include <string>
#include <string_view>

#include "api/checkpoint.h"
#include "render/renderer.h"

namespace pf::service {

inline std::string encodeCheckpoint(const Checkpoint& c) {
    return api::encodeCheckpoint(c.width, c.height, c.passes, c.photonRadius, c.evenSum, c.oddSum, c.sppmPixels);
}

// Call only on bytes api::checkCheckpoint accepted.
inline Checkpoint decodeCheckpoint(std::string_view bytes) {
    api::CheckpointData d = api::decodeCheckpoint(bytes);
    return Checkpoint{d.width,          d.height,          d.passes, d.photonRadius,
                      std::move(d.evenSum), std::move(d.oddSum), std::move(d.sppm)};
}

}  // namespace pf::service
