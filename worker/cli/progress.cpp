#include "cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <string>

namespace pf::cli {
namespace {

std::string duration(double s) {
    char buf[32];
    if (s < 60) std::snprintf(buf, sizeof buf, "%.1fs", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, int(s) / 60 % 60);
    return buf;
}

}  // namespace

Progress::Progress(int totalPasses, double timeLimit, bool enabled)
    : m_total(totalPasses), m_timeLimit(timeLimit), m_enabled(enabled), m_tty(isatty(2)) {}

void Progress::update(int passes, double elapsed) {
    if (!m_enabled) return;
    double fraction = double(passes) / m_total;
    if (m_timeLimit > 0) fraction = std::max(fraction, elapsed / m_timeLimit);
    fraction = std::min(fraction, 1.0);
    const double eta = fraction > 0 ? elapsed / fraction - elapsed : 0;
    const int width = 30, filled = int(fraction * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    if (m_tty) {
        std::fprintf(stderr, "\r[%s] pass %d/%d  %s elapsed  ETA %s   ", bar.c_str(), passes, m_total,
                     duration(elapsed).c_str(), duration(eta).c_str());
    } else {
        const int decile = int(fraction * 10);
        if (decile == m_lastDecile) return;
        m_lastDecile = decile;
        std::fprintf(stderr, "photonfarm: pass %d/%d, %s elapsed, ETA %s\n", passes, m_total,
                     duration(elapsed).c_str(), duration(eta).c_str());
    }
    std::fflush(stderr);
}

void Progress::finish(int passes, double elapsed) {
    if (!m_enabled) return;
    if (m_tty) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "photonfarm: %d passes in %s\n", passes, duration(elapsed).c_str());
}

}  // namespace pf::cli
