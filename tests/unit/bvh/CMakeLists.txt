# The BVH's meshes, hand-made trees and hit comparison are tests/support/bvh (shared with
# tests/gpu/bvh).
photonfarm_add_test(bvh_unit_tests LABEL unit SOURCES
  bvh_builder_test.cpp bvh_traverse_test.cpp bvh_wide_test.cpp ray_triangle_test.cpp ray_offset_test.cpp)
target_link_libraries(bvh_unit_tests PRIVATE photonfarm_bvh_test_support)
