# photonfarm: GPU photon mapping as a render service. One build for the engine,
# the CLI/worker, the server, the tests and the benchmarks.
cmake_minimum_required(VERSION 3.25)
project(photonfarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(PHOTONFARM_BUILD_TESTS "Build the test suites" ON)
option(PHOTONFARM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# Every dependency comes from Debian's packages (scripts/install-deps).
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian 12's OpenImageIOConfig.cmake names /usr/include/opencv4 (from an optional
# dependency) in its interface, which fails configuration without OpenCV installed;
# the library itself needs none of it, so it is found by hand.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
add_library(photonfarm_oiio INTERFACE)
target_include_directories(photonfarm_oiio INTERFACE ${OIIO_INCLUDE_DIR})
target_link_libraries(photonfarm_oiio INTERFACE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library built with OpenSSL, zlib and brotli; its
# .pc file carries the matching defines, which change class layouts.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(OpenSSL REQUIRED)
add_library(photonfarm_httplib INTERFACE)
target_link_libraries(photonfarm_httplib INTERFACE PkgConfig::HTTPLIB OpenSSL::SSL OpenSSL::Crypto
                      Threads::Threads)

# Warnings every target links; not -Werror, so a newer compiler cannot break a build.
add_library(photonfarm_warnings INTERFACE)
target_compile_options(photonfarm_warnings INTERFACE -Wall -Wextra -Wno-missing-field-initializers)

add_subdirectory(shaders)
add_subdirectory(common)
add_subdirectory(api)
add_subdirectory(scene)
add_subdirectory(worker)
add_subdirectory(server)
add_subdirectory(cmd)
add_subdirectory(bench)

if(PHOTONFARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
