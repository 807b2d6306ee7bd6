photonfarm_add_test(cli_tests LABEL integration SOURCES cli_test.cpp)
add_dependencies(cli_tests photonfarm)
photonfarm_add_test(service_tests LABEL integration SOURCES service_test.cpp)
target_link_libraries(service_tests PRIVATE photonfarm_server)
add_dependencies(service_tests photonfarm photonfarm-server)
photonfarm_add_test(batch_tests LABEL integration SOURCES batch_test.cpp)
target_link_libraries(batch_tests PRIVATE photonfarm_server)
add_dependencies(batch_tests photonfarm photonfarm-server)
photonfarm_add_test(tile_service_tests LABEL integration SOURCES tiles_test.cpp)
target_link_libraries(tile_service_tests PRIVATE photonfarm_server)
add_dependencies(tile_service_tests photonfarm)
# Worker tokens scoped to their group's leases, and revocation (in-process server).
photonfarm_add_test(worker_scope_tests LABEL integration SOURCES worker_scope_test.cpp)
target_link_libraries(worker_scope_tests PRIVATE photonfarm_server)
# The store at its edges: busy (a second SQLite connection) and full (a filled tmpfs;
# skipped without root to mount it).
photonfarm_add_test(store_faults_tests LABEL integration SOURCES store_faults_test.cpp)
target_link_libraries(store_faults_tests PRIVATE photonfarm_server)
# Interactive jobs (issue 15): a real worker steered through the real server, and the
# worker API by hand (in-process server).
photonfarm_add_test(interactive_tests LABEL integration SOURCES interactive_test.cpp)
target_link_libraries(interactive_tests PRIVATE photonfarm_server)
add_dependencies(interactive_tests photonfarm)
photonfarm_add_test(metrics_tests LABEL integration SOURCES metrics_test.cpp)
target_link_libraries(metrics_tests PRIVATE photonfarm_server)
add_dependencies(metrics_tests photonfarm)

# Trust and hostile input against the real server process (service_harness.h): scene
# uploads with their files and hostile zips, clients and ownership, slow clients and
# races, a bounded load test, and TLS.
foreach(suite upload trust hostile load tls)
  photonfarm_add_test(${suite}_tests LABEL integration SOURCES ${suite}_test.cpp)
  target_link_libraries(${suite}_tests PRIVATE photonfarm_httplib nlohmann_json::nlohmann_json)
  add_dependencies(${suite}_tests photonfarm photonfarm-server)
endforeach()
find_package(ZLIB REQUIRED)
target_link_libraries(upload_tests PRIVATE ZLIB::ZLIB)

# schemathesis (PyPI, pinned in the script) against the live server from api/openapi.yaml.
add_test(NAME Schemathesis.LiveServerMatchesOpenApi
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/schemathesis/run.sh $<TARGET_FILE:photonfarm-server>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(Schemathesis.LiveServerMatchesOpenApi PROPERTIES LABELS integration TIMEOUT 300)

# api/openapi.yaml is one self-contained, strictly valid OpenAPI 3.1 document
# (openapi/validate_spec.py: duplicate YAML keys refused, openapi-spec-validator pinned in
# the same venv, local $refs only, binary bodies, operation ids, tags, typed 2xx answers).
add_test(NAME OpenApi.ValidOpenApi31
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/openapi/validate.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(OpenApi.ValidOpenApi31 PROPERTIES LABELS integration TIMEOUT 300)

# A client made from api/openapi.yaml alone (spec_client.py: every path, method and
# parameter looked up by operationId, every answer checked against its schema) drives a
# whole job against the real server and a real worker on loopback (same venv).
add_test(NAME OpenApi.ClientFromSpecDrivesAJob
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/openapi/client_job.sh $<TARGET_FILE:photonfarm-server>
                 $<TARGET_FILE:photonfarm> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(OpenApi.ClientFromSpecDrivesAJob PROPERTIES LABELS integration TIMEOUT 400)

# A client generated from api/openapi.yaml by openapi-python-client (PyPI, pinned in
# tests/support/openapi-client-venv.sh, a venv of its own) drives a job and a batch against
# the real server and a real worker on loopback with the generated code only: uploads,
# typed bodies and errors, the EXR and the batch's zip (generated_client_job.py).
add_test(NAME OpenApi.GeneratedPythonClientDrivesAJobAndABatch
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/openapi/generated_client.sh $<TARGET_FILE:photonfarm-server>
                 $<TARGET_FILE:photonfarm> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(OpenApi.GeneratedPythonClientDrivesAJobAndABatch PROPERTIES LABELS integration TIMEOUT 500)

# Every command answers --help (exit 0) and the README's option lists agree with it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Cli.HelpMatchesReadme
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/help/check_help.py
                 $<TARGET_FILE:photonfarm> $<TARGET_FILE:photonfarm-server> ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(Cli.HelpMatchesReadme PROPERTIES LABELS integration TIMEOUT 600)
