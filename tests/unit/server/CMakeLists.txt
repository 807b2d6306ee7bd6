photonfarm_add_test(server_unit_tests LABEL unit LIBS photonfarm_server
  SOURCES job_state_machine_test.cpp job_repository_test.cpp openapi_routes_test.cpp fair_scheduling_test.cpp batch_test.cpp
          batch_api_test.cpp stored_zip_test.cpp trust_unit_test.cpp store_busy_test.cpp clock_jump_test.cpp
          lease_rate_limit_test.cpp)

# The job lifecycle's pure transitions: no SQLite, no server library.
photonfarm_add_test(transitions_tests LABEL unit LIBS photonfarm_api SOURCES transitions_test.cpp)
target_include_directories(transitions_tests PRIVATE ${PROJECT_SOURCE_DIR}/server)
