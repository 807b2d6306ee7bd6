# The render service: photonfarm_server (store, state machine, handlers) and the
# photonfarm-server executable; `photonfarm serve` links it too (worker/CMakeLists.txt).
# The server stands on common/, api/ and scene loading only (docs/architecture.md):
# no GL header, no EGL, GL or OpenImageIO (tests/unit/layers checks the link).
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(ZLIB REQUIRED)  # crc32 for the batch results zip (store/stored_zip.cpp)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # reading uploaded zips (uploads/zip_reader.cpp)

add_library(photonfarm_server STATIC
  server.cpp http_policy.cpp serve_main.cpp router.cpp job_state_machine.cpp jobs/job_rows.cpp jobs/job_repository.cpp jobs/job_repository_batches.cpp
  jobs/job_repository_leases.cpp jobs/scheduler.cpp farm_metrics.cpp worker_tokens.cpp interactive_hub.cpp
  store/database.cpp store/busy_retry.cpp store/file_store.cpp store/ids.cpp store/catalog.cpp store/stored_zip.cpp
  store/tile_store.cpp
  handlers/api_error.cpp handlers/job_requests.cpp handlers/scenes.cpp handlers/jobs.cpp handlers/batches.cpp
  handlers/workers.cpp handlers/worker_scope.cpp handlers/worker_tokens.cpp handlers/tiles.cpp
  handlers/events.cpp handlers/event_stream.cpp handlers/interactive.cpp handlers/lease_rate_limit.cpp handlers/health.cpp
  connection_guard.cpp uploads/upload_files.cpp uploads/zip_reader.cpp uploads/glb_packer.cpp)
target_include_directories(photonfarm_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(photonfarm_server
  PUBLIC photonfarm_common photonfarm_api photonfarm_scene photonfarm_httplib PkgConfig::SQLITE3 PkgConfig::LIBZIP nlohmann_json::nlohmann_json
  PRIVATE ZLIB::ZLIB photonfarm_warnings)

# The web client's default folder (serve_main.cpp) and the settings schema, embedded so
# GET /api/v1/schema/render-settings needs no source tree.
file(READ ${PROJECT_SOURCE_DIR}/api/render_settings.schema.json PF_SETTINGS_SCHEMA)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/render_settings_schema.inc
     CONTENT "R\"pfschema(@PF_SETTINGS_SCHEMA@)pfschema\"\n" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/api/render_settings.schema.json)
target_include_directories(photonfarm_server PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(photonfarm_server PRIVATE PHOTONFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(photonfarm-server main.cpp)
target_link_libraries(photonfarm-server PRIVATE photonfarm_server photonfarm_warnings)

