// The photon grid's cell size for SPPM's next pass, from the radii its pixels will
// gather with (the radius histogram the estimate pass fills, shaders/render/
// estimate.comp): the size that minimises the estimated work of all those queries.
//
// One cell size serves every query of a map, and SPPM's radii spread widely: small
// where the photons pile up (a caustic's core), up to the seeding limit where a
// pixel found fewer than k photons (its halo, a dim wall). Two medians of them, the
// first rule, let the few sparse pixels set the cells and the dense ones pay for it:
// on thin_glass the caustic estimate took 1.2 s a pass where PPPM's took 8 ms. The
// work of a query of radius R in cells of size c, its density about k / (pi R^2)
// (SPPM keeps about that many photons inside R):
//   photons read   ~ k/pi (2 + c/R)^2      (the cells overlapping its disc)
//   cells visited  ~ (2R/c + 2)^3          (the cube of cells its walk steps through)
// summed over the histogram. A query whose walk would pass a budget (KNN_MAX_CELLS
// cells, KNN_MAX_EXAMINED photons) is truncated, i.e. biased: the size chosen
// truncates the fewest queries first, and does the least work among those.
#pragma once

#include <cstdint>
#include <span>

namespace pf {

struct SppmRadiusBins {
    std::span<const uint32_t> counts;  // queries per bin
    float limit = 0;                   // bin b holds radii near limit * 2^(-(b + 0.5) / 4)
    float radius(int bin) const;
};

// The median radius of the bins (0 when empty): what `photonfarm render --json` reports.
float sppmMedianRadius(const SppmRadiusBins& bins);
// The cell size of least estimated work for `k` nearest photons (0 when empty), the
// walk's budgets being `maxCells` cells and `maxExamined` photons.
float sppmCellSize(const SppmRadiusBins& bins, uint32_t k, uint32_t maxCells, uint32_t maxExamined);

}  // namespace pf
