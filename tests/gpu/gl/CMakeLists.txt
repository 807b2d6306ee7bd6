photonfarm_add_test(gl_tests LABEL gpu SOURCES
  egl_context_test.cpp shader_library_test.cpp shared_layout_test.cpp dispatch_test.cpp)
