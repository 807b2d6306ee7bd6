// photonfarm-server: the render service's HTTP front end (see serve_main.cpp).
#include <cstdio>
#include <exception>

#include "common/error.h"
#include "serve_main.h"

int main(int argc, char** argv) {
    try {
        return pf::server::serveMain(argc, argv, 1);
    } catch (const pf::SettingsError& e) {
        std::fprintf(stderr, "photonfarm-server: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "photonfarm-server: %s\n", e.what());
        return 1;
    }
}
