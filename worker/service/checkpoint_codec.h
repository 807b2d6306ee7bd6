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
    return api::encodeCheckpoint(c.width, c.height, c.passes, c.photonRadius, c.evenSum, c.oddSum, c.sppmPixels,
                                 c.photonWorkPerPhoton);
}

// Call only on bytes api::checkCheckpoint accepted.
inline Checkpoint decodeCheckpoint(std::string_view bytes) {
    api::CheckpointData d = api::decodeCheckpoint(bytes);
    Checkpoint c;
    c.width = d.width;
    c.height = d.height;
    c.passes = d.passes;
    c.photonRadius = d.photonRadius;
    c.photonWorkPerPhoton = d.photonWorkPerPhoton;
    c.evenSum = std::move(d.evenSum);
    c.oddSum = std::move(d.oddSum);
    c.sppmPixels = std::move(d.sppm);
    return c;
}

}  // namespace pf::service
