# api/: the contract between the server, the worker and `photonfarm submit` — every
# wire type and its codec (api/openapi.yaml names them). Depends on common/ and JSON
# only; the typed HTTP client (api/client/) adds cpp-httplib.
add_library(photonfarm_api STATIC render_settings.cpp worker_protocol.cpp job_contract.cpp device_memory.cpp)
target_include_directories(photonfarm_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(photonfarm_api PUBLIC photonfarm_common nlohmann_json::nlohmann_json PRIVATE photonfarm_warnings)

# The one typed client (the worker, `photonfarm submit`, the integration tests).
add_library(photonfarm_api_client STATIC client/server_client.cpp)
target_link_libraries(photonfarm_api_client PUBLIC photonfarm_api photonfarm_httplib PRIVATE photonfarm_warnings)
