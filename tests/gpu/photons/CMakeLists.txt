photonfarm_add_test(photon_builder_gpu_tests LABEL gpu SOURCES
  photon_cases.cpp grid_scan_test.cpp exact_builder_test.cpp stencil_builder_test.cpp
  build_rate_test.cpp)
# The estimates' searches on the GPU (kNN, radius, SPPM) against knn_reference and
# sppm_reference, through knn_harness.
photonfarm_add_test(knn_gpu_tests LABEL gpu SOURCES
  knn_harness.cpp knn_gpu_test.cpp knn_hard_cases_test.cpp radius_gpu_test.cpp
  sppm_gpu_test.cpp gather_walls_test.cpp)
# gather_walls_test traces the walls beside a query against a BVH of test meshes.
target_link_libraries(knn_gpu_tests PRIVATE photonfarm_bvh_test_support)
# The stratified numbers of photon and eye paths (lib/sobol.glsl): nets, uniformity, independence.
photonfarm_add_test(sequence_gpu_tests LABEL gpu SOURCES sequence_test.cpp)
