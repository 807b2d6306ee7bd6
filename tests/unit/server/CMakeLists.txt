photonfarm_add_test(server_unit_tests LABEL unit
  SOURCES job_state_machine_test.cpp openapi_routes_test.cpp fair_scheduling_test.cpp batch_test.cpp
          batch_api_test.cpp stored_zip_test.cpp trust_unit_test.cpp)
target_link_libraries(server_unit_tests PRIVATE photonfarm_server)

photonfarm_add_test(tile_format_tests LABEL unit SOURCES tile_format_test.cpp)
