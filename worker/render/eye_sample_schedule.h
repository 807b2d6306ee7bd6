// How many eye samples per pixel each photon map serves (issue 12, "photon work
// reused"). Knaus and Zwicker's progressive photon mapping allows any number of eye
// samples per photon pass; the paper's Figure 1 traces photons only when geometry or
// lighting changes. Where tracing and building a map costs more than an eye sample,
// the map is kept for several.
//
// The cost model. One photon pass and the M eye samples it serves cost
// T = W_p + M W_e; the error of their mean is V = V_p + V_e / M, where V_p is the
// map's own noise and bias (shared by every sample that reads it) and V_e the eye
// side's (pixel footprint, light sampling, the estimates' positions). The error
// reached per unit of time, 1 / (V T), is best at M = sqrt((V_e / V_p) (W_p / W_e)).
// The split of the variance is not known before the render; the model takes the
// even share the issue asks for (V_e = V_p), so M = sqrt(W_p / W_e), rounded, in
// [1, kMaxEyeSamplesPerMap].
//
// The work is counted, not timed: W_p from the first photon pass's traced photon rays
// and stored photons, W_e from its eye rays, shadow rays and estimate queries, each in
// eye-ray equivalents (the constants below, from the stage times of bench/README.md,
// "Eye samples per photon map", 2-core llvmpipe). Counts are the same on every
// machine for one seed, so one seed still gives one image across a farm, and a
// resumed render follows the schedule of the uninterrupted one (the checkpoint keeps
// photonWorkPerPhoton). Later passes scale W_p by their photon count over the first
// pass's (PhotonBudget "auto" grows it), so M grows with the photons.
//
// SPPM updates each pixel's statistics once per photon map (Hachisuka and Jensen
// 2009): a second eye sample would count the same photons twice, so plans with an
// SPPM map keep M = 1.
//
// The image sums: every eye sample of photon pass p goes into the even sum when p is
// even, the odd one otherwise, so the two halves of the reference-free error estimate
// never share a map (they would be correlated and the estimate too low).
#pragma once

#include <cstdint>
#include <vector>

namespace pf {

// What the first photon pass and its eye sample did (render/renderer.cpp counts them).
struct PassWork {
    uint64_t photonsEmitted = 0;
    uint64_t photonRays = 0;     // photon rays intersected, all bounces
    uint64_t photonsStored = 0;  // into every map
    uint64_t eyeRays = 0;        // all bounces
    uint64_t shadowRays = 0;
    uint64_t estimateQueries = 0;  // per map estimated, summed over maps
    uint32_t k = 32;               // the estimates' k (their cost grows with it)
};

// Eye-ray equivalents: photon rays cost about what eye rays do (intersect + scatter
// against intersect + shade), an emitted photon a quarter (light sampling), a shadow
// ray half (any hit, no shading), a stored photon a fifth (the grid build), an
// estimate query kEstimatePerK per k (a gather over about 2k photons in the cells
// around its radius).
constexpr double kPhotonRayWork = 1.0;
constexpr double kEmittedPhotonWork = 0.25;
constexpr double kShadowRayWork = 0.5;
constexpr double kStoredPhotonWork = 0.2;
constexpr double kEstimatePerK = 0.08;
constexpr uint32_t kMaxEyeSamplesPerMap = 16;

// W_p / (photons emitted) / W_e of the first pass; 0 when it traced nothing.
double photonWorkPerPhoton(const PassWork& first);

// M for a photon pass that emits `photons`: round(sqrt(W_p / W_e)) in [1, max].
uint32_t eyeSamplesPerMap(double photonWorkPerPhoton, uint64_t photons);

class EyeSampleSchedule {
public:
    // fixed: every map serves that many samples (the setting eyeSamplesPerMap; 1 for
    // SPPM or no photons); 0: from the measure, the first map one.
    explicit EyeSampleSchedule(uint32_t fixed = 1) : m_fixed(fixed) {}

    // Known after the first photon pass (or from a checkpoint); until then M = 1.
    void setPhotonWorkPerPhoton(double w) { m_workPerPhoton = w; }
    double photonWorkPerPhoton() const { return m_workPerPhoton; }
    uint32_t fixed() const { return m_fixed; }

    // Appends photon pass p's sample count, given how many photons it emits; call for
    // p = 0, 1, ... as the render reaches them (the counts come from PhotonBudget).
    void addPhotonPass(uint64_t photons);
    uint32_t photonPasses() const { return uint32_t(m_samples.size()); }
    uint32_t samplesOf(uint32_t photonPass) const { return m_samples.at(photonPass); }
    // The first eye pass of photon pass p (p <= photonPasses()).
    uint64_t firstEyePass(uint32_t photonPass) const;
    // Eye samples of the even (or odd) photon passes among the first `eyePasses`.
    uint64_t samplesInHalf(uint64_t eyePasses, bool odd) const;

private:
    uint32_t m_fixed;
    double m_workPerPhoton = 0;
    std::vector<uint32_t> m_samples;  // per photon pass
};

}  // namespace pf
