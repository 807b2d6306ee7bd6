# Shares the meshes and the hit comparison with tests/unit/bvh.
photonfarm_add_test(bvh_gpu_tests LABEL gpu SOURCES
  bvh_trace_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/bvh/test_meshes.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/bvh/test_trees.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/bvh/hit_compare.cpp)
