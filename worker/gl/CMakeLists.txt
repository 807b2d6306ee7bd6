target_sources(photonfarm_engine PRIVATE
  egl_context.cpp gl_debug.cpp buffer.cpp shader_library.cpp compute_program.cpp shader_stage.cpp dispatch.cpp
  texture.cpp framebuffer.cpp graphics_program.cpp draw.cpp buffer_texture.cpp)
