photonfarm_add_test(knn_gpu_tests LABEL gpu SOURCES
  knn_harness.cpp knn_gpu_test.cpp knn_hard_cases_test.cpp radius_gpu_test.cpp
  knn_throughput_test.cpp sppm_gpu_test.cpp)
