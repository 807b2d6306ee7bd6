target_sources(photonfarm_engine PRIVATE
  light_table.cpp frame_constants.cpp scene_packing.cpp gpu_scene.cpp render_plan.cpp photon_maps.cpp sppm_cell_size.cpp eye_passes.cpp renderer.cpp tile_packer.cpp)
