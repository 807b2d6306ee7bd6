# tinygltf is compiled here (tiny_gltf_impl.cpp) against Debian's stb, rather than
# linked as Debian's shared library, so the fuzzer instruments its parser too.
target_sources(photonfarm_engine PRIVATE)
target_include_directories(photonfarm_engine PRIVATE /usr/include/stb)
