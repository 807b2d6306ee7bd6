# Shares the meshes, trees and hit comparison with tests/unit/bvh (tests/support/bvh).
photonfarm_add_test(bvh_gpu_tests LABEL gpu SOURCES bvh_trace_test.cpp gather_radius_test.cpp)
target_link_libraries(bvh_gpu_tests PRIVATE photonfarm_bvh_test_support)
