# Embeds every GLSL file and shared header under shaders/ into the binary, so the
# engine never looks shaders up at run time (PHOTONFARM_SHADER_DIR may override this
# for development). The generated table maps "render/shade.comp" -> source text.
file(GLOB_RECURSE PHOTONFARM_SHADER_FILES CONFIGURE_DEPENDS
     RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     *.comp *.glsl *.h *.vert *.frag)

set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
set(abs_files)
foreach(f IN LISTS PHOTONFARM_SHADER_FILES)
  list(APPEND abs_files ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()

add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUTPUT=${embedded}
          "-DFILES=${PHOTONFARM_SHADER_FILES}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${abs_files} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding ${CMAKE_CURRENT_SOURCE_DIR} shaders"
  VERBATIM)

add_library(photonfarm_shaders STATIC ${embedded})
# The shared headers are C++ too (shared/types.h, shared/bindings.h).
target_include_directories(photonfarm_shaders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(photonfarm_shaders PUBLIC glm::glm)
