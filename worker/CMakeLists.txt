# The engine library (gl, bvh, photons, render, image; scene loading is its own GL-free
# photonfarm_scene), the subcommands (cli/) and the worker service; the photonfarm
# executable is cmd/'s.
add_library(photonfarm_engine STATIC)
target_include_directories(photonfarm_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(photonfarm_engine
  PUBLIC photonfarm_common photonfarm_api photonfarm_scene photonfarm_shaders glm::glm nlohmann_json::nlohmann_json
         OpenGL::OpenGL OpenGL::EGL photonfarm_oiio Threads::Threads
  PRIVATE photonfarm_warnings)
target_compile_definitions(photonfarm_engine PUBLIC GLM_FORCE_XYZW_ONLY)

# Each pipeline folder lists its own sources.
add_subdirectory(gl)
add_subdirectory(bvh)
add_subdirectory(photons)
add_subdirectory(render)
add_subdirectory(image)
add_subdirectory(cli)

# The worker side of the render service (`photonfarm worker`).
add_subdirectory(service)
