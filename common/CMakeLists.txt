# common/: what every layer stands on — errors with their location, checks, the logger,
# SHA-256, the clock and the command-line parser. Depends on the standard library only.
add_library(photonfarm_common STATIC log.cpp sha256.cpp args.cpp)
target_include_directories(photonfarm_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(photonfarm_common PUBLIC Threads::Threads PRIVATE photonfarm_warnings)
