// Photons where the camera looks (issue 32): constants shared by the emission guide's
// passes and the C++ that binds them (worker/photons/emission_guide.h says why and how).
//
// An emission guide is a piecewise-constant density over the unit square of the two
// random numbers that place a punctual or directional light's photon (the direction of
// a point or spot light, the point on a sun's emission disc), learned from which of its
// photons ended stored where eye paths read the map. Guides are numbered per guided
// light: light ordinal g (GpuLight.meta.w = g + 1) has guide g for its regular photons
// and guide guidedLights + g for its aimed caustic photons.
#ifndef PF_SHARED_EMISSION_GUIDE_H
#define PF_SHARED_EMISSION_GUIDE_H

// Cells per side of a guide: 64 x 64 = 4096 cells.
#define EMISSION_GUIDE_RES 64
#define EMISSION_GUIDE_CELLS 4096
// Guided lights at most; a scene's further punctual lights emit unguided.
#define EMISSION_GUIDE_MAX_LIGHTS 64

// A photon's tag (GpuRay.meta.w while it is traced, low 22 bits of GpuPhoton.power.w's
// bits once stored): 0 unguided, else (guide + 1) << 12 | cell.
#define PHOTON_TAG_CELL_BITS 12u
#define PHOTON_TAG_MASK 0x3fffffu
// Words stored in a GpuPhoton's w fields carry this bit, so that as floats they are
// normal numbers (never a denormal a float path might flush to zero).
#define PHOTON_WORD_MARK 0x40000000u

// Voxels of the view occupancy along the scene's longest axis (cubic voxels).
#define VIEW_OCCUPANCY_RES 64
#define VIEW_OCCUPANCY_VOXELS (VIEW_OCCUPANCY_RES * VIEW_OCCUPANCY_RES * VIEW_OCCUPANCY_RES)

// BINDING_GUIDE_STATS: the useful stores of the last learned pass per map, then per
// guide g (GUIDE_STAT_PER_GUIDE + g) and, after all guides, the useful stores of every
// pass so far (GUIDE_STAT_PER_GUIDE + guides + g). Stored counts are the tracer's.
#define GUIDE_STAT_GLOBAL_USEFUL 0
#define GUIDE_STAT_CAUSTIC_USEFUL 1
#define GUIDE_STAT_PER_GUIDE 2

// The share of a learned guide's density that stays uniform over the square, so that
// every photon path keeps a positive density (the image does not change, only its noise).
#define EMISSION_GUIDE_UNIFORM 0.3
// Useful stores a guide must have seen (all passes) before it leaves the uniform density.
#define EMISSION_GUIDE_MIN_USEFUL 64u

#endif
