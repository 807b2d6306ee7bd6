photonfarm_add_test(render_gpu_tests LABEL gpu SOURCES renderer_test.cpp emission_guide_test.cpp frame_settings_test.cpp photon_render_test.cpp hard_cases_test.cpp sampling_test.cpp brdf_test.cpp material_render_test.cpp caustic_profile_test.cpp camera_connection_test.cpp far_origin_test.cpp light_portal_test.cpp environment_light_test.cpp rough_dielectric_test.cpp split_render_test.cpp render_passes_test.cpp)
photonfarm_add_test(tile_gpu_tests LABEL gpu SOURCES tile_packer_test.cpp)
# The output stages, each pass against its CPU twin (render/output_reference.h).
photonfarm_add_test(output_gpu_tests LABEL gpu SOURCES output_passes_test.cpp)
# Issue 15: the interactive camera (Renderer::setCamera, pick).
photonfarm_add_test(interactive_gpu_tests LABEL gpu SOURCES interactive_camera_test.cpp)
