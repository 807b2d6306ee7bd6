// The progress line on stderr: passes done, elapsed, ETA. Redrawn in place on a
// terminal; on a pipe or file one line per 10% so logs stay short.
#pragma once

#include <cstdio>

namespace pf::cli {

class Progress {
public:
    Progress(int totalPasses, double timeLimit, bool enabled);
    void update(int passes, double elapsed);
    void finish(int passes, double elapsed);

private:
    int m_total;
    double m_timeLimit;
    bool m_enabled;
    bool m_tty;
    int m_lastDecile = -1;
};

}  // namespace pf::cli
