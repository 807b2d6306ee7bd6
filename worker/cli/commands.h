// The photonfarm subcommands of the worker side (`photonfarm serve` is the server's
// serveMain, dispatched by cmd/photonfarm.cpp). Each returns the process exit code:
//   0 success, 1 render or GPU failure, 2 bad usage or settings, 3 bad scene,
//   4 no usable GPU/EGL device.
#pragma once

namespace pf::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitScene = 3;
constexpr int kExitNoDevice = 4;

int renderCommand(int argc, char** argv);
int infoCommand(int argc, char** argv);
int workerCommand(int argc, char** argv);
int submitCommand(int argc, char** argv);

}  // namespace pf::cli
