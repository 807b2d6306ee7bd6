# libFuzzer target for the glTF loader; added only with -DPHOTONFARM_FUZZ=ON, with clang
# (tests/fuzz/run-fuzz configures build-fuzz/ so). The loader's sources (common/sha256,
# common/log, scene/*, tinygltf and stb_image included) are compiled again here with
# coverage and sanitizers into a library without GL, so nothing but the loader runs.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PHOTONFARM_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

get_property(scene_sources GLOBAL PROPERTY PHOTONFARM_SCENE_SOURCES)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

add_library(photonfarm_scene_fuzz STATIC ${scene_sources} ${PROJECT_SOURCE_DIR}/common/log.cpp)
target_include_directories(photonfarm_scene_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/worker ${PROJECT_SOURCE_DIR}
                           PRIVATE /usr/include/stb)
target_link_libraries(photonfarm_scene_fuzz PUBLIC glm::glm nlohmann_json::nlohmann_json)
target_compile_definitions(photonfarm_scene_fuzz PUBLIC GLM_FORCE_XYZW_ONLY)
target_compile_options(photonfarm_scene_fuzz PRIVATE ${sanitizers} -fsanitize=fuzzer-no-link)
foreach(source IN LISTS scene_sources)
  if(source MATCHES "tiny_gltf_impl.cpp$")
    set_source_files_properties(${source} PROPERTIES COMPILE_OPTIONS -w)
  endif()
endforeach()

add_executable(gltf_loader_fuzz gltf_loader_fuzz.cpp)
target_link_libraries(gltf_loader_fuzz PRIVATE photonfarm_scene_fuzz)
target_compile_options(gltf_loader_fuzz PRIVATE ${sanitizers} -fsanitize=fuzzer)
target_link_options(gltf_loader_fuzz PRIVATE ${sanitizers} -fsanitize=fuzzer)
