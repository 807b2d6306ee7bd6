photonfarm_add_test(bvh_unit_tests LABEL unit SOURCES
  bvh_builder_test.cpp bvh_traverse_test.cpp bvh_wide_test.cpp ray_triangle_test.cpp ray_offset_test.cpp
  test_meshes.cpp test_trees.cpp hit_compare.cpp)
