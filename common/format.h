// Numbers in messages and reports: `significant` digits in the shortest of fixed and
// exponent form (printf's %g), e.g. 0.5, 1024, 1.5e+07.
#pragma once

#include <sstream>
#include <string>

namespace pf {

inline std::string formatNumber(double v, int significant = 6) {
    std::ostringstream s;
    s.precision(significant);
    s << v;
    return s.str();
}

}  // namespace pf
