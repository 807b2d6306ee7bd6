# Test suites. Each folder mirrors a source folder and says what it needs by label:
#   unit        no GL context
#   gpu         needs an EGL/OpenGL 4.5 context (llvmpipe in CI)
#   integration whole executables (CLI) on real files
# photonfarm_add_test(NAME LABEL label [LIBS lib...] SOURCES ...) makes one GoogleTest
# binary and registers each TEST with CTest under that label. It links the engine
# unless LIBS names what it needs instead (a test of a lower layer links only that
# layer, so it cannot lean on the engine by accident).
find_package(GTest REQUIRED)
include(GoogleTest)

function(photonfarm_add_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  if(T_LIBS)
    target_link_libraries(${name} PRIVATE ${T_LIBS} photonfarm_test_support)
  else()
    target_link_libraries(${name} PRIVATE photonfarm_engine photonfarm_test_support photonfarm_gpu_test_support)
  endif()
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main photonfarm_warnings)
  target_compile_definitions(${name} PRIVATE
    PHOTONFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PHOTONFARM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT 600
                       DISCOVERY_TIMEOUT 60)
endfunction()

# tests/support: helpers shared by the suites. The GL-free part links common/ only; the
# EGL context for GPU tests is its own library.
add_library(photonfarm_test_support STATIC support/test_paths.cpp)
target_include_directories(photonfarm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(photonfarm_test_support PUBLIC photonfarm_common GTest::gtest)
add_library(photonfarm_gpu_test_support STATIC support/gpu_context.cpp)
target_link_libraries(photonfarm_gpu_test_support PUBLIC photonfarm_test_support photonfarm_engine)
# The BVH tests' meshes, hand-made trees and hit comparison (tests/unit/bvh, tests/gpu/bvh).
add_library(photonfarm_bvh_test_support STATIC support/bvh/test_meshes.cpp support/bvh/test_trees.cpp
            support/bvh/hit_compare.cpp)
target_link_libraries(photonfarm_bvh_test_support PUBLIC photonfarm_test_support photonfarm_engine
                      photonfarm_warnings)
target_compile_definitions(photonfarm_test_support PRIVATE
  PHOTONFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PHOTONFARM_BINARY_DIR="${PROJECT_BINARY_DIR}")

file(GLOB suite_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/unit/* ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*
     ${CMAKE_CURRENT_SOURCE_DIR}/integration)
foreach(dir IN LISTS suite_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Hosts lost and found: tests/farm (label farm).
add_subdirectory(farm)

# The Blender add-on in bpy: tests/blender (labels integration, blender).
add_subdirectory(blender)

if(PHOTONFARM_FUZZ)
  add_subdirectory(fuzz)
endif()

# The web client end to end in Debian's chromium (tests/browser/e2e.mjs, playwright-core
# from tests/browser/package-lock.json: `npm ci --prefix tests/browser`, which
# scripts/test runs). Skipped (77) only when that node_modules is missing.
find_program(PHOTONFARM_NODE node)
if(PHOTONFARM_NODE)
  add_test(NAME Browser.EndToEnd
           COMMAND ${PHOTONFARM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/e2e.mjs)
  set_tests_properties(Browser.EndToEnd PROPERTIES
    LABELS browser TIMEOUT 300 SKIP_RETURN_CODE 77
    ENVIRONMENT "PHOTONFARM_SERVER=$<TARGET_FILE:photonfarm-server>;PHOTONFARM_BIN=$<TARGET_FILE:photonfarm>;PHOTONFARM_ARTIFACTS=${PROJECT_BINARY_DIR}/browser-artifacts")
  # The interactive preview (issue 15): drags, latency from move to changed pixels.
  add_test(NAME Browser.Interactive
           COMMAND ${PHOTONFARM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/interactive.mjs)
  set_tests_properties(Browser.Interactive PROPERTIES
    LABELS browser TIMEOUT 300 SKIP_RETURN_CODE 77
    ENVIRONMENT "PHOTONFARM_SERVER=$<TARGET_FILE:photonfarm-server>;PHOTONFARM_BIN=$<TARGET_FILE:photonfarm>;PHOTONFARM_ARTIFACTS=${PROJECT_BINARY_DIR}/browser-artifacts")
endif()
