# Scene loading and validation: a GL-free library (photonfarm_scene) that the server
# (upload checks) and the engine both use, so it lives beside them, not inside worker/.
# tinygltf is compiled here (tiny_gltf_impl.cpp) against Debian's stb, rather than
# linked as Debian's shared library, so the fuzzer instruments its parser too.
# The list is also published as a global property for tests/fuzz, which compiles the
# same sources with sanitizers into a library without GL.
set(scene_sources
  camera_selection.cpp
  file_access_policy.cpp
  glb_container.cpp
  gltf_accessors.cpp
  gltf_animation.cpp
  gltf_environment.cpp
  gltf_extensions.cpp
  gltf_images.cpp
  gltf_lights_cameras.cpp
  gltf_loader.cpp
  gltf_materials.cpp
  gltf_meshes.cpp
  gltf_nodes.cpp
  gltf_portals.cpp
  gltf_preflight.cpp
  gltf_tangents.cpp
  gltf_textures.cpp
  gltf_values.cpp
  scene.cpp
  scene_origin.cpp
  scene_summary.cpp
  tiny_gltf_impl.cpp)
add_library(photonfarm_scene STATIC ${scene_sources})
target_include_directories(photonfarm_scene PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE /usr/include/stb)
target_link_libraries(photonfarm_scene PUBLIC photonfarm_common glm::glm nlohmann_json::nlohmann_json
                      PRIVATE photonfarm_warnings)
target_compile_definitions(photonfarm_scene PUBLIC GLM_FORCE_XYZW_ONLY)
# Third-party code: its warnings are not ours to fix.
set_source_files_properties(tiny_gltf_impl.cpp PROPERTIES COMPILE_OPTIONS -w)

# The fuzzer builds the loader on its own: scene sources plus what they use of common/.
list(TRANSFORM scene_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_property(GLOBAL PROPERTY PHOTONFARM_SCENE_SOURCES ${scene_sources}
             ${PROJECT_SOURCE_DIR}/common/sha256.cpp)
