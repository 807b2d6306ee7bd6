# The worker side of the render service: `photonfarm worker` (worker_command.cpp).
# worker_loop.cpp (the lease loop's states, heartbeats, back-offs) is GL-free, its own
# library, so tests/unit/service drives it against a fake server.
add_library(photonfarm_worker_loop STATIC worker_loop.cpp)
target_include_directories(photonfarm_worker_loop PUBLIC ${PROJECT_SOURCE_DIR}/worker)
target_link_libraries(photonfarm_worker_loop PUBLIC photonfarm_api_client photonfarm_common PRIVATE photonfarm_warnings)

add_library(photonfarm_worker_service STATIC worker_service.cpp tile_sender.cpp interactive_lease.cpp)
target_link_libraries(photonfarm_worker_service
  PUBLIC photonfarm_worker_loop photonfarm_engine PRIVATE photonfarm_warnings)
