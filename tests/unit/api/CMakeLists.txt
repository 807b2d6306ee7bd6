photonfarm_add_test(api_tests LABEL unit SOURCES render_settings_test.cpp)
