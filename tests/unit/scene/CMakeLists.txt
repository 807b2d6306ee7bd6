find_package(ZLIB REQUIRED)  # PNGs written by the tests
photonfarm_add_test(scene_tests LABEL unit LIBS photonfarm_scene SOURCES
  gltf_test_builder.cpp
  camera_selection_test.cpp
  gltf_animation_test.cpp
  gltf_loader_geometry_test.cpp
  gltf_loader_malformed_test.cpp
  gltf_loader_materials_test.cpp
  gltf_loader_scenes_test.cpp
  gltf_loader_security_test.cpp
  gltf_portals_test.cpp
  gltf_environment_test.cpp
  scene_origin_test.cpp
  scene_summary_test.cpp)
target_link_libraries(scene_tests PRIVATE ZLIB::ZLIB)
target_include_directories(scene_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
