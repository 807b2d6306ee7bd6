// How many photons each pass traces: the `photons` and `causticPhotons` settings, a
// count every pass or "auto" (the default).
//
// Why "auto" grows the count with the passes. With the radius chosen to hold k
// photons (photon_maps.h), a pass's photon-map estimate has about the same variance
// whatever the photon count N: fewer photons only widen the radius, r^2 ~ k / N, and
// with it the bias, which grows with r^2. Early on the image error is variance — eye
// samples and the k-photon estimates — and N buys nothing but tracing time; later the
// bias, which averaging does not remove, is what is left, and N is what shrinks it.
// So "auto" starts at a quarter of the pixel count (the first images come as fast as
// the eye pass allows) and grows as sqrt(pass + 1), up to twice the pixel count: on
// the bench scenes at 256x256 on llvmpipe that is where tracing costs about what the
// eye pass and its estimates cost (bench/README.md, "Photon budget"). The estimates'
// radii follow the count (PhotonMaps: r^2 scales by N_0 / N_pass on top of the
// progressive schedule), so each pass's variance stays where it was while its bias
// falls faster than the schedule alone would take it.
// The counts depend on the settings, the image size, the pass and what the last pass
// saw (the caustic probe below) — never on measured times — so one seed gives one
// image on every machine of a farm, and a resumed render traces what the uninterrupted
// one would have (but for the probe, which a resumed render starts without).
// causticPhotons "auto" is half of the pass's photons, and 100 000 at least, where the
// plan has a caustic map (else 0). The floor is there because a caustic is as sharp as
// the photons that drew it: its error is the bias, which the eye-side balance above
// does not weigh. At 64x64 the caustic profile test (tests/gpu/render/
// caustic_profile_test.cpp: the glass sphere's caustic and the mirror ring's cusp
// against Mitsuba's particle tracer) fails with half of "auto" (4 096 at most), even
// after 192 passes, and passes after its 24 with 100 000; at 256x256 the ring reaches
// relMSE 1.30e-3 in 64 passes with 100 000 against 1.52e-3 with 65 536, in less time
// (photonfarm_bench --scenes caustic_ring --width 256 --height 256 --passes 64
// --caustic-photons 100000, and 65536; bench/README.md, "Photon budget").
// Only what can be seen is traced: after a pass in which no caustic-map estimate found
// any light (the estimate pass counts them, GpuStats::causticEstimatesLit) — the camera
// sees no caustic, directly or through mirrors and glass — "auto" aims a probe of a
// sixteenth as many the next pass, and the full count again once a probe is seen.
// The mean does not change (every photon carries its share of the light's power); a
// caustic nobody sees just costs less.
#pragma once

#include <cstdint>
#include <string>

#include "api/render_settings.h"

namespace pf {

struct PassPhotons {
    uint32_t photons = 0;         // emitted from the lights
    uint32_t causticPhotons = 0;  // aimed at the mirrors and glass (caustic map only)
};

class PhotonBudget {
public:
    // Pixels from settings.width x settings.height; `causticMap`: the plan has one.
    PhotonBudget(const RenderSettings& settings, bool causticMap);

    // The counts of pass `pass` (0-based); `causticSeen`: whether the last pass's
    // caustic estimates found light (auto caustic photons drop to a probe if not).
    PassPhotons forPass(uint32_t pass, bool causticSeen = true) const;
    // The counts of the last pass a render of `passes` passes traces: the most it needs.
    PassPhotons most(uint32_t passes) const;
    bool automatic() const { return m_autoPhotons; }
    // One line for the render plan.
    std::string describe() const;

private:
    uint32_t photonsForPass(uint32_t pass) const;

    bool m_autoPhotons, m_autoCaustic, m_causticMap;
    uint32_t m_photons, m_causticPhotons;  // the explicit counts
    uint32_t m_first = 0, m_ceiling = 0;   // auto
};

}  // namespace pf
