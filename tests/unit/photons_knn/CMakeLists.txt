photonfarm_add_test(knn_unit_tests LABEL unit SOURCES knn_reference_test.cpp)
