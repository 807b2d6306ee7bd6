photonfarm_add_test(photon_unit_tests LABEL unit SOURCES photon_grid_test.cpp photon_grid_far_test.cpp stencil_layout_test.cpp sppm_reference_test.cpp)
# worker/photons/knn_reference: the kNN searches' CPU reference.
photonfarm_add_test(knn_unit_tests LABEL unit SOURCES knn_reference_test.cpp)
