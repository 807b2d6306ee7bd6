# The photonfarm executable: the worker side's subcommands (worker/cli/) and, for
# `photonfarm serve`, the server (server/serve_main.h). Built into the build's worker/
# folder, where the scripts, tests and documents have always found it.
add_executable(photonfarm photonfarm.cpp)
target_link_libraries(photonfarm PRIVATE photonfarm_cli photonfarm_server photonfarm_warnings)
set_target_properties(photonfarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/worker)
