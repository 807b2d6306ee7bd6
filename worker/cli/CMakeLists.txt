target_sources(photonfarm_engine PRIVATE settings_flags.cpp progress.cpp render_command.cpp info_command.cpp)
