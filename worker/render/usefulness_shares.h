// The usefulness statistic as `render --json` (photons.lastPass.usefulness) and the
// bench (progress.csv) report it: of the photons a counted pass emitted, the share
// stored where eye paths read each map (photons/emission_guide.h, PhotonUsefulness).
// The caustic map's share is of the aimed caustic photons, or of the regular ones
// where none were aimed (its photons then come from them).
#pragma once

#include <cstdint>

#include "render/photon_maps.h"

namespace pf {

struct UsefulShares {
    double global = 0, caustic = 0;  // 0 where nothing was emitted
};

inline UsefulShares usefulShares(const PhotonPassStats& p) {
    auto share = [](uint32_t n, uint32_t of) { return of > 0 ? double(n) / of : 0.0; };
    const uint32_t aimed = p.usefulnessOf.causticPhotons;
    return {share(p.usefulness.globalUseful, p.usefulnessOf.photons),
            share(p.usefulness.causticUseful, aimed > 0 ? aimed : p.usefulnessOf.photons)};
}

}  // namespace pf
