target_sources(photonfarm_engine PRIVATE image_io.cpp environment_image.cpp)
