// photonfarm: the command-line front end. See README.md "CLI" for every option.
// The one place the two sides of the service meet: render, info, worker and submit are
// the worker side's subcommands (worker/cli/), serve is the server's own entry point
// (server/serve_main.h, as photonfarm-server runs it), so that nothing under worker/
// includes the server (scripts/check-layers).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "common/error.h"
#include "server/serve_main.h"

namespace {

const char* kUsage =
    "usage: photonfarm <command> [options]\n"
    "\n"
    "commands:\n"
    "  render SCENE -o OUT.exr|OUT.png   progressive render to files\n"
    "      --width N --height N          image size (640 x 480)\n"
    "      --passes N                    samples per pixel (16)\n"
    "      --time-limit SECONDS          stop early after this long (0: none)\n"
    "      --seed N                      random seed (1): same seed, same image\n"
    "      --camera N                    glTF camera index (first, or a framing camera)\n"
    "      --max-depth N                 specular bounces per eye path (8)\n"
    "      --exposure STOPS --tone-curve clamp|aces   PNG tone mapping\n"
    "      --settings FILE.json          settings as JSON (api/render_settings.schema.json)\n"
    "      --half                        EXR as half floats\n"
    "      --json                        print a JSON summary with per-stage GPU times\n"
    "      --quiet                       no progress line\n"
    "      --egl-device N --require-gpu --gpu-validation\n"
    "  info SCENE [--json]               what the scene contains and what is not modelled\n"
    "  serve --data DIR --port N         the render service (same as photonfarm-server --help)\n"
    "  worker --server URL [--token T --name N --require-gpu --checkpoint-every S\n"
    "         --preview-every S --cache-dir DIR --max-jobs N --egl-device N]\n"
    "                                    render jobs leased from a server\n"
    "  submit SCENE --server URL [render options --priority N --name S --label k=v\n"
    "         --cameras all|0,2 | --transforms FILE.json | --animation-frames START:END:FPS\n"
    "         --wait --output DIR --json]    queue a job or a batch of frames on a server\n"
    "\n"
    "photonfarm COMMAND --help lists every option of a command.\n"
    "exit codes: 0 ok, 1 render failure, 2 bad usage or settings, 3 bad scene, 4 no GPU\n";

}  // namespace

int main(int argc, char** argv) {
    using namespace pf;
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? cli::kExitUsage : cli::kExitOk;
    }
    const std::string command = argv[1];
    try {
        if (command == "render") return cli::renderCommand(argc, argv);
        if (command == "info") return cli::infoCommand(argc, argv);
        if (command == "worker") return cli::workerCommand(argc, argv);
        if (command == "serve") return server::serveMain(argc, argv, 2);
        if (command == "submit") return cli::submitCommand(argc, argv);
        std::fprintf(stderr, "photonfarm: unknown command '%s'\n\n%s", command.c_str(), kUsage);
        return cli::kExitUsage;
    } catch (const SettingsError& e) {
        std::fprintf(stderr, "photonfarm: %s\n", e.what());
        return cli::kExitUsage;
    } catch (const SceneError& e) {
        std::fprintf(stderr, "photonfarm: %s\n", e.what());
        return cli::kExitScene;
    } catch (const ContextError& e) {
        std::fprintf(stderr, "photonfarm: %s\n", e.what());
        return cli::kExitNoDevice;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "photonfarm: %s\n", e.what());
        return cli::kExitFailure;
    } catch (...) {
        std::fprintf(stderr, "photonfarm: unknown failure\n");
        return cli::kExitFailure;
    }
}
