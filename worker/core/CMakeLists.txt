target_sources(photonfarm_engine PRIVATE log.cpp sha256.cpp)
