photonfarm_add_test(cli_tests LABEL integration SOURCES cli_test.cpp)
add_dependencies(cli_tests photonfarm)
