photonfarm_add_test(api_tests LABEL unit LIBS photonfarm_api
  SOURCES render_settings_test.cpp tile_set_test.cpp contract_test.cpp)
