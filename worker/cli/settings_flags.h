// The render settings as command-line flags (--width, --photon-map, ...) and
// --settings FILE.json. Values go through RenderSettings::fromJson, so the CLI
// validates exactly as the service does.
#pragma once

#include <set>
#include <string>

#include "cli/args.h"
#include "render_settings.h"

namespace pf::cli {

std::set<std::string> settingValueFlags();    // flags that take a value, --settings too
std::set<std::string> settingBooleanFlags();  // --cone-filter
RenderSettings settingsFrom(const Args& args);

}  // namespace pf::cli
