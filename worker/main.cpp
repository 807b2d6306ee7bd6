// photonfarm: the command-line front end (render, info). See README.md "CLI".
#include <cstdio>

int main() {
    std::fprintf(stderr, "photonfarm: the CLI is being assembled\n");
    return 2;
}
