// The only way photonfarm includes tinygltf. Its configuration macros change class
// layouts and inline constructors, so every file must see the same ones.
//   TINYGLTF_NO_FS              no built-in file access at all: the only callbacks are
//                               FileAccessPolicy's (an unset callback fails the load)
//   TINYGLTF_NO_STB_IMAGE       images are decoded by gltf_images.cpp, with limits
//   TINYGLTF_NO_STB_IMAGE_WRITE we never write glTF
#pragma once

#define TINYGLTF_NO_FS
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>
