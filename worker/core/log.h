// A small leveled logger on stderr. Lines look like
//   photonfarm [info] EglContext: chose device 0 (llvmpipe, software)
// Verbosity comes from PHOTONFARM_LOG (error|warn|info|debug), default info.
#pragma once

#include <string>

namespace pf::log {

enum class Level { kError = 0, kWarn = 1, kInfo = 2, kDebug = 3 };

void setLevel(Level level);
Level level();
void write(Level level, const std::string& message);

inline void error(const std::string& m) { write(Level::kError, m); }
inline void warn(const std::string& m) { write(Level::kWarn, m); }
inline void info(const std::string& m) { write(Level::kInfo, m); }
inline void debug(const std::string& m) { write(Level::kDebug, m); }

}  // namespace pf::log
