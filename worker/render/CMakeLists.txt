target_sources(photonfarm_engine PRIVATE
  light_table.cpp environment_map.cpp frame_constants.cpp scene_packing.cpp scene_features.cpp gpu_scene.cpp render_plan.cpp photon_budget.cpp eye_sample_schedule.cpp photon_maps.cpp sppm_cell_size.cpp
  eye_passes.cpp first_hit_passes.cpp resolve_pass.cpp tonemap_pass.cpp error_estimate_pass.cpp output_reference.cpp renderer.cpp tile_packer.cpp
  octahedral.cpp scene_layout.cpp image_bands.cpp device_memory.cpp)
