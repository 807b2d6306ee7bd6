#include "render/photon_budget.h"

#include <algorithm>
#include <cmath>

namespace pf {
namespace {

// Counts are multiples of this: a count seen in a log or a stage table reads as what it is.
constexpr uint32_t kGranule = 256;
// Below this a map of a small image is too sparse to say anything about its lights.
constexpr uint32_t kLeastAuto = 4096;
// Emitted photons a pass at most (stored ones are 2-4 times as many).
constexpr uint32_t kMostAuto = 1u << 22;
// The fewest aimed caustic photons "auto" traces a pass (see photon_budget.h).
constexpr uint32_t kLeastAutoCaustic = 100000;
// Aimed caustic photons are divided by this while no estimate sees their caustic.
constexpr uint32_t kCausticProbe = 16;

uint32_t granular(double photons) {
    const double clamped = std::clamp(photons, double(kGranule), double(kMostAuto));
    return uint32_t(std::lround(clamped / kGranule)) * kGranule;
}

// "auto"'s first pass: a quarter of the pixels.
uint32_t firstAutoCount(uint32_t pixels) { return granular(std::max<double>(kLeastAuto, pixels / 4.0)); }

}  // namespace

PhotonBudget::PhotonBudget(const RenderSettings& s, bool causticMap)
    : m_autoPhotons(s.photons == RenderSettings::kAutoPhotons),
      m_autoCaustic(s.causticPhotons == RenderSettings::kAutoPhotons),
      m_causticMap(causticMap),
      m_photons(m_autoPhotons ? 0u : uint32_t(s.photons)),
      m_causticPhotons(m_autoCaustic ? 0u : uint32_t(s.causticPhotons)) {
    if (m_autoPhotons) {
        const uint32_t pixels = uint32_t(s.width) * uint32_t(s.height);
        m_first = firstAutoCount(pixels);
        // The ceiling servers hold "auto" to, to the granule below: no pass exceeds it.
        m_ceiling = std::max(m_first, uint32_t(s.mostPhotonsPerPass()) / kGranule * kGranule);
    }
}

uint32_t PhotonBudget::photonsForPass(uint32_t pass) const {
    if (!m_autoPhotons) return m_photons;
    return std::min(m_ceiling, granular(m_first * std::sqrt(double(pass) + 1.0)));
}

PassPhotons PhotonBudget::forPass(uint32_t pass, bool causticSeen) const {
    PassPhotons p;
    p.photons = photonsForPass(pass);
    if (!m_causticMap) return p;
    if (!m_autoCaustic) {
        p.causticPhotons = m_causticPhotons;
        return p;
    }
    p.causticPhotons = std::max(kLeastAutoCaustic, p.photons / 2);
    if (!causticSeen) p.causticPhotons = std::max(kGranule, p.causticPhotons / kCausticProbe);
    return p;
}

PassPhotons PhotonBudget::most(uint32_t passes) const {
    return forPass(passes > 0 ? passes - 1 : 0);  // the counts never fall
}

std::string PhotonBudget::describe() const {
    std::string caustic;
    if (m_causticMap)
        caustic =
            m_autoCaustic ? "; caustic photons auto: half as many, 100000 at least, aimed at the mirrors and glass "
                            "(a sixteenth while the camera sees no caustic)"
            : m_causticPhotons > 0
                ? "; " + std::to_string(m_causticPhotons) + " caustic photons a pass aimed at the mirrors and glass"
                : "; caustic photons from the regular ones";
    if (!m_autoPhotons) return std::to_string(m_photons) + " photons a pass" + caustic;
    return "photons auto: " + std::to_string(m_first) + " in the first pass (a quarter of the pixels), growing as "
           "sqrt(pass + 1) to at most " + std::to_string(m_ceiling) + " (twice the pixels): the bias shrinks "
           "with the radius, r^2 ~ 1/photons, while each pass's estimate variance stays" + caustic;
}

}  // namespace pf
