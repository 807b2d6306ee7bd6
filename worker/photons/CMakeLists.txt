target_sources(photonfarm_engine PRIVATE photon_grid.cpp photon_tracer.cpp knn_reference.cpp sppm_reference.cpp
  photon_map_builder.cpp
  grid_count_pass.cpp grid_scan_pass.cpp grid_scatter_pass.cpp counting_builder.cpp
  bitonic_sort_pass.cpp cell_search_pass.cpp bitonic_gather_pass.cpp bitonic_builder.cpp
  stencil_slots.cpp stencil_init_pass.cpp stencil_route_pass.cpp stencil_collect_pass.cpp
  stencil_builder.cpp emission_guide.cpp)
