#include <gtest/gtest.h>

#include <cmath>

#include "render/eye_sample_schedule.h"

namespace pf {

// The work model in eye-ray equivalents: photon rays, emitted and stored photons
// against eye rays, shadow rays and estimate queries (render/eye_sample_schedule.h).
TEST(EyeSampleSchedule, WorkPerPhotonCountsEachKindAtItsWeight) {
    PassWork w;
    w.photonsEmitted = 1000;
    w.photonRays = 3000;
    w.photonsStored = 2000;
    w.eyeRays = 400;
    w.shadowRays = 200;
    w.estimateQueries = 100;
    w.k = 25;
    const double photonWork = 3000 * kPhotonRayWork + 1000 * kEmittedPhotonWork + 2000 * kStoredPhotonWork;
    const double eyeWork = 400 + 200 * kShadowRayWork + 100 * 25 * kEstimatePerK;
    EXPECT_DOUBLE_EQ(photonWorkPerPhoton(w), photonWork / 1000 / eyeWork);
    w.photonsEmitted = 0;
    EXPECT_EQ(photonWorkPerPhoton(w), 0.0) << "nothing traced: unknown";
    w.photonsEmitted = 1000;
    w.eyeRays = w.shadowRays = w.estimateQueries = 0;
    EXPECT_EQ(photonWorkPerPhoton(w), 0.0) << "no eye work: unknown, not infinite";
}

// M = round(sqrt(W_p / W_e)): the time-times-variance optimum with the variance shared
// evenly; never below one, never above the ceiling, one for an unknown measure.
TEST(EyeSampleSchedule, SamplesPerMapIsTheRoundedSquareRootOfTheWorkRatio) {
    EXPECT_EQ(eyeSamplesPerMap(0.0, 1000000), 1u);
    EXPECT_EQ(eyeSamplesPerMap(std::nan(""), 1000), 1u);
    EXPECT_EQ(eyeSamplesPerMap(1e-4, 1000), 1u);   // ratio 0.1: photons are cheap
    EXPECT_EQ(eyeSamplesPerMap(1e-3, 1000), 1u);   // ratio 1
    EXPECT_EQ(eyeSamplesPerMap(1e-3, 9000), 3u);   // ratio 9
    EXPECT_EQ(eyeSamplesPerMap(1e-3, 12000), 3u);  // sqrt 12 = 3.46
    EXPECT_EQ(eyeSamplesPerMap(1e-3, 13000), 4u);  // sqrt 13 = 3.61
    EXPECT_EQ(eyeSamplesPerMap(1.0, 1000000), kMaxEyeSamplesPerMap);
}

// The first photon pass measures and serves one sample; later ones follow the measure
// and their photon count; a fixed count (the setting, or 1 for SPPM) holds throughout.
TEST(EyeSampleSchedule, FirstPassMeasuresLaterPassesFollowTheirPhotons) {
    EyeSampleSchedule s(0);
    s.setPhotonWorkPerPhoton(1e-3);
    s.addPhotonPass(9000);
    s.addPhotonPass(9000);
    s.addPhotonPass(16000);  // a grown budget: more samples per map
    ASSERT_EQ(s.photonPasses(), 3u);
    EXPECT_EQ(s.samplesOf(0), 1u);
    EXPECT_EQ(s.samplesOf(1), 3u);
    EXPECT_EQ(s.samplesOf(2), 4u);
    EXPECT_EQ(s.firstEyePass(0), 0u);
    EXPECT_EQ(s.firstEyePass(1), 1u);
    EXPECT_EQ(s.firstEyePass(2), 4u);
    EXPECT_EQ(s.firstEyePass(3), 8u);

    EyeSampleSchedule sppm(1);
    sppm.setPhotonWorkPerPhoton(1e-3);
    for (int p = 0; p < 4; ++p) sppm.addPhotonPass(1000000);
    for (uint32_t p = 0; p < 4; ++p) EXPECT_EQ(sppm.samplesOf(p), 1u);
    EXPECT_EQ(sppm.firstEyePass(4), 4u);

    EyeSampleSchedule four(4);  // eyeSamplesPerMap 4: the first map too, whatever the measure
    for (int p = 0; p < 3; ++p) four.addPhotonPass(10);
    for (uint32_t p = 0; p < 3; ++p) EXPECT_EQ(four.samplesOf(p), 4u);
    EXPECT_EQ(four.firstEyePass(2), 8u);
}

// The error estimate's halves split by photon pass: eye passes 0 | 1 2 3 | 4 5 6 7 are
// maps 0 (even), 1 (odd), 2 (even); a count that ends inside a map takes part of it.
TEST(EyeSampleSchedule, HalvesSplitByPhotonPassParity) {
    EyeSampleSchedule s(0);
    s.setPhotonWorkPerPhoton(1e-3);
    s.addPhotonPass(9000);
    s.addPhotonPass(9000);
    s.addPhotonPass(16000);
    EXPECT_EQ(s.samplesInHalf(1, false), 1u);
    EXPECT_EQ(s.samplesInHalf(1, true), 0u);
    EXPECT_EQ(s.samplesInHalf(3, true), 2u);
    EXPECT_EQ(s.samplesInHalf(6, false), 3u);
    EXPECT_EQ(s.samplesInHalf(6, true), 3u);
    EXPECT_EQ(s.samplesInHalf(8, false), 5u);
    EXPECT_EQ(s.samplesInHalf(8, true), 3u);
    EXPECT_EQ(s.samplesInHalf(100, false) + s.samplesInHalf(100, true), 8u) << "only passes scheduled";
}

}  // namespace pf
