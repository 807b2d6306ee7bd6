// An interactive lease (issue 15): the scene, its BVH and photon maps stay on the GPU
// while the client moves the camera. Per pass: poll the camera (without waiting while
// the view still refines, up to a second once it has its passes), take the newest
// one — updates that came faster than a pass are coalesced on the server — and
// restart the eye accumulation only (Renderer::setCamera: no photon re-trace, no
// upload, no shader build); answer pending picks with the CPU pick ray; render one
// pass; post the whole image as one frame whose tile set carries the camera version
// (its view field); heartbeat. The first frame after a move is coarse: one sample per
// 4x4 block (Renderer::preview, from the resident maps, pass 0 in its tile set), and
// the camera is polled again before a full pass starts, so a drag streams coarse
// frames; then the view refines pass by pass up to the settings' passes, where the
// worker idles on the camera poll.
// Never checkpointed: a worker taking over a dead one's lease starts afresh from the
// lease's camera, the newest the client sent. Ends when the server says the lease is
// over (the client cancelled, went idle or away) or the worker stops.
#pragma once

#include <atomic>

#include "api/client/server_client.h"
#include "api/render_settings.h"
#include "api/worker_protocol.h"
#include "common/clock.h"
#include "scene/scene.h"
#include "service/worker_loop.h"

namespace pf::service {

struct InteractiveOptions {
    int tileSize = 64;
    int previewFactor = 4;  // the coarse first frame: 1/4 of the resolution each way
    // A pass checks this often for a newer camera and, when one came, stops there: a
    // move made while a pass renders waits a part of it, not the whole.
    int cameraChecksPerPass = 8;
};

// Throws LeaseEnded when the lease is over (always: an interactive job has no result).
void runInteractiveLease(const api::Lease& lease, const Scene& scene, const RenderSettings& settings,
                         api::WorkerApi& api, const Clock& clock, const std::atomic<bool>& stop, LeaseKeeper& keeper,
                         const InteractiveOptions& options);

}  // namespace pf::service
