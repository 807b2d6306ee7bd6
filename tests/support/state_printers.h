// GoogleTest prints the job store's state enums by their wire names ("running", not
// "4-byte object <02-00 00-00>") in a failed expectation.
#pragma once

#include <ostream>

#include "api/states.h"
#include "jobs/transitions.h"

namespace pf::api {
inline void PrintTo(JobState s, std::ostream* os) { *os << toString(s); }
inline void PrintTo(BatchState s, std::ostream* os) { *os << toString(s); }
}  // namespace pf::api

namespace pf::server {
inline void PrintTo(LeaseState s, std::ostream* os) { *os << toString(s); }
}  // namespace pf::server
