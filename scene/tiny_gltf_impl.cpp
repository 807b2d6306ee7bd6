// tinygltf and stb_image compiled into the engine (rather than linking Debian's
// libtinygltf.so) so that the fuzzer instruments their parsers too. stb_image decodes
// only the two formats glTF 2.0 allows.
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#include <stb_image.h>

// tinygltf 2.7.0 forgets <fstream> under TINYGLTF_NO_FS (its writers, never called).
#include <fstream>

#define TINYGLTF_IMPLEMENTATION
#include "scene/tiny_gltf_config.h"
