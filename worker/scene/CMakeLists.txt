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
  gltf_extensions.cpp
  gltf_images.cpp
  gltf_lights_cameras.cpp
  gltf_loader.cpp
  gltf_materials.cpp
  gltf_meshes.cpp
  gltf_nodes.cpp
  gltf_preflight.cpp
  gltf_textures.cpp
  gltf_values.cpp
  scene.cpp
  scene_summary.cpp
  tiny_gltf_impl.cpp)
target_sources(photonfarm_engine PRIVATE ${scene_sources})
target_include_directories(photonfarm_engine PRIVATE /usr/include/stb)
# Third-party code: its warnings are not ours to fix.
set_source_files_properties(tiny_gltf_impl.cpp PROPERTIES COMPILE_OPTIONS -w)

# The fuzzer builds the loader on its own: scene sources plus what they use of core/.
list(TRANSFORM scene_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_property(GLOBAL PROPERTY PHOTONFARM_SCENE_SOURCES ${scene_sources}
             ${CMAKE_CURRENT_SOURCE_DIR}/../core/sha256.cpp)
