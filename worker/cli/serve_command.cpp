// photonfarm serve [options]: the render service's server, the same as photonfarm-server
// (server/serve_main.cpp).
#include "cli/commands.h"
#include "serve_main.h"

namespace pf::cli {

int serveCommand(int argc, char** argv) { return server::serveMain(argc, argv, 2); }

}  // namespace pf::cli
