# The photonfarm subcommands of the worker side (render, info, worker, submit): a
# library over the engine and the worker service, which the executable (cmd/) links
# with the server for `photonfarm serve`.
add_library(photonfarm_cli STATIC
  settings_flags.cpp progress.cpp render_command.cpp info_command.cpp worker_command.cpp submit_command.cpp
  scene_upload.cpp)
target_link_libraries(photonfarm_cli PUBLIC photonfarm_engine photonfarm_worker_service PRIVATE photonfarm_warnings)
