target_sources(photonfarm_engine PRIVATE log.cpp)
