// Decoding a glTF's images (PNG and JPEG, by stb_image) for tinygltf, within a pixel
// budget that holds for the whole scene: a small file can declare a huge image, so
// the dimensions are read from the header and refused before anything is allocated.
#pragma once

#include <cstddef>

namespace tinygltf {
class TinyGLTF;
}

namespace pf {

class ImageDecoder {
public:
    explicit ImageDecoder(size_t maxTotalPixels) : m_pixelsLeft(maxTotalPixels) {}
    // Makes gltf decode through this object, which must outlive the load.
    void install(tinygltf::TinyGLTF& gltf);

private:
    size_t m_pixelsLeft;
};

}  // namespace pf
