target_sources(photonfarm_engine PRIVATE
  bvh_builder.cpp bvh_wide.cpp bvh_validate.cpp bvh_traverse_reference.cpp
  ray_triangle_reference.cpp ray_offset.cpp)
# These mirror GLSL whose intermediates are `precise`; a fused multiply-add here
# (e.g. under -march=native) would round differently and break the bit-for-bit match.
set_source_files_properties(ray_triangle_reference.cpp ray_offset.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
