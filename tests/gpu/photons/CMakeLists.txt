photonfarm_add_test(photon_builder_gpu_tests LABEL gpu SOURCES
  photon_cases.cpp grid_scan_test.cpp exact_builder_test.cpp stencil_builder_test.cpp
  build_rate_test.cpp)
