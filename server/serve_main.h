// `photonfarm-server [options]` and `photonfarm serve [options]`: flags and
// environment → ServerConfig, then serve until SIGTERM or SIGINT.
#pragma once

namespace pf::server {

// argv[first..] are the options. Returns the process exit code.
int serveMain(int argc, char** argv, int first);

}  // namespace pf::server
