# The layer rule (docs/architecture.md): who may include whom, over the include lines;
# and, in this build, that the server compiled no GL/EGL/OpenImageIO header and that
# photonfarm-server links none of their libraries.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layers.IncludeRules COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers)
set_tests_properties(Layers.IncludeRules PROPERTIES LABELS unit TIMEOUT 60)
if(CMAKE_GENERATOR MATCHES "Ninja")
  add_test(NAME Layers.ServerHasNoGl
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers --build ${PROJECT_BINARY_DIR})
  set_tests_properties(Layers.ServerHasNoGl PROPERTIES LABELS unit TIMEOUT 60)
endif()
# The column limit .clang-format states holds for every tracked C++ line (scripts/check-columns).
add_test(NAME Format.LinesFitTheColumnLimit COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-columns)
set_tests_properties(Format.LinesFitTheColumnLimit PROPERTIES LABELS unit TIMEOUT 60)
