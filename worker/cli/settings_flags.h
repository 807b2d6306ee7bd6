// The render settings as command-line flags (--width, --photon-map, ...) and
// --settings FILE.json. Values go through RenderSettings::fromJson, so the CLI
// validates exactly as the service does. Two flags compute a setting: --frame N
// (with --fps F, 24 by default) sets time = N / F, and --camera-transform takes
// "m0 ... m15" or @FILE.json for cameraTransform.
#pragma once

#include <set>
#include <string>

#include "common/args.h"
#include "api/render_settings.h"

namespace pf::cli {

std::set<std::string> settingValueFlags();    // flags that take a value, --settings too
std::set<std::string> settingBooleanFlags();  // --cone-filter
RenderSettings settingsFrom(const Args& args);
// The lines of --help that list the flags above (every one of them).
const char* settingsUsage();

}  // namespace pf::cli
