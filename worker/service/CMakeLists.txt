# The worker side of the render service: `photonfarm worker` (worker_command.cpp).
add_library(photonfarm_worker_service STATIC server_client.cpp worker_service.cpp tile_sender.cpp)
target_include_directories(photonfarm_worker_service PUBLIC ${PROJECT_SOURCE_DIR}/worker)
target_link_libraries(photonfarm_worker_service
  PUBLIC photonfarm_engine photonfarm_httplib nlohmann_json::nlohmann_json PRIVATE photonfarm_warnings)
