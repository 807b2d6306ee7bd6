# The contract shared by the CLI, the worker and the server: render settings.
add_library(photonfarm_api STATIC render_settings.cpp)
target_include_directories(photonfarm_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/worker)
target_link_libraries(photonfarm_api PUBLIC nlohmann_json::nlohmann_json PRIVATE photonfarm_warnings)
