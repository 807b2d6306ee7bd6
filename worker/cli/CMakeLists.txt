# The photonfarm subcommands: part of the executable (worker/CMakeLists.txt), not of
# the engine library, which they stand on.
set(PHOTONFARM_CLI_SOURCES
  cli/settings_flags.cpp cli/progress.cpp cli/render_command.cpp cli/info_command.cpp
  cli/worker_command.cpp cli/submit_command.cpp cli/scene_upload.cpp cli/serve_command.cpp
  PARENT_SCOPE)
