// KHR_debug output turned into exceptions that name the pass.
//
// The driver calls our callback from inside a GL call, where throwing is not allowed,
// so the callback records the first error and `throwPendingError(pass)` raises it as
// GlError once the call returns. `dispatch()` (dispatch.h) calls it after each launch.
// With validation on, output is synchronous so the error belongs to the last call;
// otherwise glGetError is polled as well, which is cheap and does not stall.
#pragma once

#include <string>

namespace pf::gl {

void installDebugOutput(bool synchronous);
// Raises GlError(pass, message) when the driver reported an error since the last call.
void throwPendingError(const std::string& pass);
// Forgets errors the driver reported, for callers that raise their own (a failed compile).
void discardPendingErrors();

}  // namespace pf::gl
