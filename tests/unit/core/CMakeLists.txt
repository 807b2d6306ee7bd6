photonfarm_add_test(core_unit_tests LABEL unit SOURCES log_test.cpp)
