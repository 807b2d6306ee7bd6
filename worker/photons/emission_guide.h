// Photons where the camera looks (issue 32). A sun over a closed room sends almost all
// of the photons emitted over the scene's bounding disc onto the outside of its walls;
// a point light over a large floor lights much that the camera never sees; caustic
// photons aimed at the bounding sphere of a glass sphere and a mirror ring mostly miss
// both. Each punctual and directional light therefore has an emission guide per kind
// of photon (regular, aimed caustic): a 64 x 64 piecewise-constant density over the two
// random numbers that place its photon (the direction of a point or spot light, the
// point on a sun's emission disc), learned from which of its photons were stored where
// eye paths read the maps. It is the visibility-driven photon tracing of Hachisuka and
// Jensen (2011) without the Markov chain: a learned distribution of emission, with 30 %
// of the density kept uniform so that every path stays possible, and every
// photon's flux divided by the density it was drawn with, so that the image does not
// change — only where its photons go, and with that its noise.
//
// Per photon pass (every eighth where no guide learns: then it is only the statistic
// `render --json` reports, render/photon_maps.cpp), all on the GPU:
//  1. the estimate pass marks the view occupancy: a 64^3 voxel grid over the scene
//     whose words hold the sides (six axis directions) of the surfaces queries stood on;
//  2. before the next pass traces, the usefulness pass reads the last pass's stored
//     photons — each carries the side it landed on and the guide cell that emitted it
//     (GpuPhoton's w words) — and counts, per map and per guide cell, those in an
//     occupied voxel on an occupied side (so the outside of a zero-thickness wall does
//     not count for the room behind it);
//  3. the learn pass adds count / density to each cell's usefulness (an estimate that
//     does not favour cells because they were sampled more) and writes the next pass's
//     cdf and densities.
// Counts are integers and the sums run in a fixed order, so one seed gives one image.
// By default (emissionGuide = auto) only directional lights use their guides: a sun's
// photons start on a disc over the whole scene, where the waste is largest (sun room,
// 256x256, 16 passes: 0.9 % of the emitted photons stored where the eye reads, 30 %
// guided; the relMSE at 128 passes 5.9e-4 -> 1.8e-4: bench/README.md). Point and spot
// lights use them with emissionGuide = all: on caustic_ring (a point light inside the
// view) at 256x256 the guided render reached at equal time about the error of the
// unguided one, and at 24x18 its weighted photons (up to 1/0.3) made fireflies.
// Area lights (emissive triangles) emit unguided: their photons' position and
// direction are four numbers, and the lights usually stand where the camera looks.
// What a resumed render does not carry: the checkpoint holds no guide, so the render
// resumes uniform and learns again (a pass or two), as it reseeds the caustic probe.
#pragma once

#include <cstdint>
#include <vector>

#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "gl/shader_library.h"

namespace pf {

// What the usefulness pass found of one photon pass: the photons stored where eye paths
// read the maps, per map and per guide; the stored counts are the tracer's
// (PhotonTraceResult), which the caller fills in.
struct PhotonUsefulness {
    uint32_t globalStored = 0, globalUseful = 0;
    uint32_t causticStored = 0, causticUseful = 0;
    std::vector<uint32_t> guideUseful;  // guide g (emission_guide.h's numbering)
    bool measured = false;              // false until a pass was learned from
};

class EmissionGuide {
public:
    // `guidedLights`: lights with a guide (LightTable::guidedLights); 0 still measures
    // usefulness, for the statistics.
    EmissionGuide(uint32_t guidedLights, const gl::Defines& variant);

    uint32_t guidedLights() const { return m_lights; }
    uint32_t guides() const { return 2 * m_lights; }
    // The cdf and densities emit_photons.comp samples.
    void bindForEmission() const;
    // The view occupancy estimate.comp marks (HAS_VIEW_OCCUPANCY).
    void bindForEstimates() const;
    // After the eye passes that read a photon pass's maps: which of its stored photons
    // were useful (the tracer's buffers, as traced), the guides learn from them, and
    // the occupancy starts over for the next pass. The frame block must be bound.
    void learn(const gl::Buffer& global, uint32_t globalCount, const gl::Buffer& caustic, uint32_t causticCount);
    // The last learn()'s counts (a read-back; call it when the GPU has caught up).
    PhotonUsefulness usefulness() const;
    // The camera moved: what the old view taught counts a quarter in the next learn.
    void viewChanged() { m_keep = 0.25f; }

private:
    // The learn pass over every guide (emission_guide_learn.comp).
    void learnGuides();

    uint32_t m_lights;
    float m_keep = 1.0f;
    bool m_learned = false;
    gl::Buffer m_table, m_counts, m_learnedUse, m_occupancy, m_stats;
    gl::ComputeProgram m_usefulness, m_learn;
};

}  // namespace pf
