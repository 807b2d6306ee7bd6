#include "photons/emission_guide.h"

#include <algorithm>

#include "gl/dispatch.h"
#include "shared/bindings.h"
#include "shared/emission_guide.h"

namespace pf {
namespace {

constexpr size_t kCells = EMISSION_GUIDE_CELLS;

size_t statWords(uint32_t guides) { return GUIDE_STAT_PER_GUIDE + 2 * size_t(guides); }

}  // namespace

EmissionGuide::EmissionGuide(uint32_t guidedLights, const gl::Defines& variant)
    : m_lights(std::min<uint32_t>(guidedLights, EMISSION_GUIDE_MAX_LIGHTS)),
      m_usefulness("photons/photon_usefulness.comp", variant),
      m_learn("photons/emission_guide_learn.comp", variant) {
    const size_t cells = std::max<size_t>(1, guides()) * kCells;
    m_table = gl::Buffer(cells * 2 * sizeof(float));
    m_table.clear();
    m_counts = gl::Buffer(cells * sizeof(uint32_t));
    m_counts.clear();
    m_learnedUse = gl::Buffer(cells * sizeof(float));
    m_learnedUse.clear();
    m_occupancy = gl::Buffer(size_t(VIEW_OCCUPANCY_VOXELS) * sizeof(uint32_t));
    m_occupancy.clear();
    m_stats = gl::Buffer(statWords(guides()) * sizeof(uint32_t));
    m_stats.clear();
    learnGuides();  // nothing learned yet: the learn pass writes every guide uniform
}

void EmissionGuide::learnGuides() {
    if (guides() == 0) return;
    m_table.bindStorage(BINDING_GUIDE_TABLE);
    m_counts.bindStorage(BINDING_GUIDE_COUNTS);
    m_learnedUse.bindStorage(BINDING_GUIDE_LEARNED);
    m_stats.bindStorage(BINDING_GUIDE_STATS);
    m_learn.set("u_guides", guides());
    m_learn.set("u_keep", m_keep);
    gl::dispatch("photons: learn emission", m_learn, uint64_t(guides()) * WORKGROUP_SIZE);
    m_keep = 1.0f;
}

void EmissionGuide::bindForEmission() const { m_table.bindStorage(BINDING_GUIDE_TABLE); }

void EmissionGuide::bindForEstimates() const { m_occupancy.bindStorage(BINDING_VIEW_OCCUPANCY); }

void EmissionGuide::learn(const gl::Buffer& global, uint32_t globalCount, const gl::Buffer& caustic,
                          uint32_t causticCount) {
    // This pass's counters start at zero; the all-pass useful stores per guide stay.
    m_stats.clearRange(0, (GUIDE_STAT_PER_GUIDE + size_t(guides())) * sizeof(uint32_t));
    m_occupancy.bindStorage(BINDING_VIEW_OCCUPANCY);
    m_counts.bindStorage(BINDING_GUIDE_COUNTS);
    m_stats.bindStorage(BINDING_GUIDE_STATS);
    m_usefulness.set("u_guides", guides());
    auto count = [&](const gl::Buffer& photons, uint32_t n, uint32_t map) {
        if (n == 0) return;
        photons.bindStorage(BINDING_PHOTONS);
        m_usefulness.set("u_count", n);
        m_usefulness.set("u_map", map);
        gl::dispatch("photons: usefulness", m_usefulness, n);
    };
    count(global, globalCount, 0u);
    count(caustic, causticCount, 1u);
    learnGuides();
    m_occupancy.clear();
    m_learned = true;
}

PhotonUsefulness EmissionGuide::usefulness() const {
    PhotonUsefulness u;
    if (!m_learned) return u;
    const std::vector<uint32_t> w = m_stats.download<uint32_t>(statWords(guides()));
    u.measured = true;
    u.globalUseful = w[GUIDE_STAT_GLOBAL_USEFUL];
    u.causticUseful = w[GUIDE_STAT_CAUSTIC_USEFUL];
    u.guideUseful.assign(w.begin() + GUIDE_STAT_PER_GUIDE, w.begin() + GUIDE_STAT_PER_GUIDE + guides());
    return u;
}

}  // namespace pf
